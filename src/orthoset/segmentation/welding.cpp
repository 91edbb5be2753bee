#include "orthoset/segmentation/welding.hpp"

#include <algorithm>
#include <numeric>

namespace orthoset {

WeldedMesh weld_duplicate_vertices(const Mesh& mesh) {
  WeldedMesh out;
  const int n = mesh.num_vertices();
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int v) {
    const Vec3& p = mesh.positions[static_cast<size_t>(v)];
    return std::array<double, 3>{p.x(), p.y(), p.z()};
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  out.to_welded.assign(static_cast<size_t>(n), -1);
  // Welded vertices keep the input order of their first representative.
  std::vector<int> rep(static_cast<size_t>(n));
  for (size_t i = 0; i < order.size(); ++i) {
    const int v = order[i];
    rep[static_cast<size_t>(v)] =
        (i > 0 && key(order[i - 1]) == key(v)) ? rep[static_cast<size_t>(order[i - 1])] : v;
  }
  for (int v = 0; v < n; ++v) {
    const int r = rep[static_cast<size_t>(v)];
    if (r == v) {
      out.to_welded[static_cast<size_t>(v)] = out.mesh.num_vertices();
      out.mesh.positions.push_back(mesh.positions[static_cast<size_t>(v)]);
    }
  }
  for (int v = 0; v < n; ++v) {
    const int r = rep[static_cast<size_t>(v)];
    if (r != v) {
      out.to_welded[static_cast<size_t>(v)] = out.to_welded[static_cast<size_t>(std::min(r, v))];
      ++out.merged;
    }
  }
  for (const Face& f : mesh.faces) {
    const Face g{out.to_welded[static_cast<size_t>(f[0])], out.to_welded[static_cast<size_t>(f[1])],
                 out.to_welded[static_cast<size_t>(f[2])]};
    if (g[0] != g[1] && g[1] != g[2] && g[0] != g[2]) out.mesh.faces.push_back(g);
  }
  return out;
}

std::vector<int> unweld(const std::vector<int>& welded_values, const std::vector<int>& to_welded) {
  std::vector<int> out(to_welded.size());
  for (size_t v = 0; v < to_welded.size(); ++v) out[v] = welded_values[static_cast<size_t>(to_welded[v])];
  return out;
}

}  // namespace orthoset
