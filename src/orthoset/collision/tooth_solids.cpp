#include "orthoset/collision/tooth_solids.hpp"

#include <string>
#include <vector>

#include "orthoset/mesh/error.hpp"

namespace orthoset {

std::map<int, Mesh> cut_by_labels(const Mesh& scan, std::span<const int> labels) {
  if (labels.size() != scan.positions.size())
    throw InvalidInput("cut_by_labels: " + std::to_string(labels.size()) + " labels for " +
                       std::to_string(scan.positions.size()) + " vertices.");
  std::map<int, Mesh> teeth;
  std::map<int, std::vector<int>> remap;  // per label: scan vertex -> tooth vertex (-1: not yet)
  for (const Face& f : scan.faces) {
    const int l = labels[static_cast<size_t>(f[0])];
    if (l == 0 || labels[static_cast<size_t>(f[1])] != l || labels[static_cast<size_t>(f[2])] != l) continue;
    Mesh& t = teeth[l];
    std::vector<int>& r = remap[l];
    if (r.empty()) r.assign(scan.positions.size(), -1);
    Face g;
    for (size_t k = 0; k < 3; ++k) {
      int& idx = r[static_cast<size_t>(f[k])];
      if (idx < 0) {
        idx = t.num_vertices();
        t.positions.push_back(scan.positions[static_cast<size_t>(f[k])]);
      }
      g[k] = idx;
    }
    t.faces.push_back(g);
  }
  return teeth;
}

}  // namespace orthoset
