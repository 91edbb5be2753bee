#include "orthoset/teeth/weld_labels.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "orthoset/mesh/error.hpp"
#include "orthoset/segmentation/welding.hpp"

namespace orthoset {

WeldedArch weld_labelled_arch(const Mesh& mesh, const std::vector<int>& vertex_labels) {
  if (vertex_labels.size() != mesh.positions.size()) {
    throw InvalidInput(
        fmt::format("weld: {} labels for {} vertices", vertex_labels.size(), mesh.positions.size()));
  }
  WeldedMesh w = weld_duplicate_vertices(mesh);
  WeldedArch out;
  out.merged = w.merged;
  out.labels.assign(w.mesh.positions.size(), -1);
  for (size_t v = 0; v < vertex_labels.size(); ++v) {
    int& l = out.labels[static_cast<size_t>(w.to_welded[v])];
    const int lv = vertex_labels[v];
    if (l == -1 || l == 0) {
      l = lv;  // a tooth label wins over gum: the seam copy of a crown is its margin
    } else if (l != -2 && lv != 0 && lv != l) {
      l = -2;  // two teeth
      ++out.conflicts;
    }
  }
  for (int& l : out.labels) l = std::max(l, 0);
  out.mesh = std::move(w.mesh);
  out.to_welded = std::move(w.to_welded);
  return out;
}

}  // namespace orthoset
