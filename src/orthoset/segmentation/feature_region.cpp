#include "orthoset/segmentation/feature_region.hpp"

#include "orthoset/mesh/measures.hpp"

namespace orthoset {

std::vector<double> vertex_areas(const Mesh& mesh) {
  std::vector<double> a(mesh.positions.size(), 0.0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double third = face_area(mesh, f) / 3.0;
    for (int v : mesh.faces[static_cast<size_t>(f)]) a[static_cast<size_t>(v)] += third;
  }
  return a;
}

int remove_small_components(const Mesh& mesh, const MeshTopology& topo, std::vector<char>& flags, char value,
                            double min_area) {
  const std::vector<double> area = vertex_areas(mesh);
  const int n = topo.num_vertices();
  std::vector<char> seen(static_cast<size_t>(n), 0);
  std::vector<int> stack, comp;
  int removed = 0;
  for (int s = 0; s < n; ++s) {
    if (seen[static_cast<size_t>(s)] || flags[static_cast<size_t>(s)] != value) continue;
    comp.clear();
    stack.assign(1, s);
    seen[static_cast<size_t>(s)] = 1;
    double total = 0;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      comp.push_back(v);
      total += area[static_cast<size_t>(v)];
      for (int w : topo.vertex_neighbors(v))
        if (!seen[static_cast<size_t>(w)] && flags[static_cast<size_t>(w)] == value) {
          seen[static_cast<size_t>(w)] = 1;
          stack.push_back(w);
        }
    }
    if (total < min_area) {
      for (int v : comp) flags[static_cast<size_t>(v)] = static_cast<char>(!value);
      ++removed;
    }
  }
  return removed;
}

std::vector<char> concave_feature_region(const Mesh& mesh, const MeshTopology& topo,
                                         const Curvature& curvature, const FeatureOptions& options) {
  std::vector<char> flags(mesh.positions.size(), 0);
  for (size_t v = 0; v < flags.size(); ++v) flags[v] = curvature.k_min[v] < -options.threshold;
  remove_small_components(mesh, topo, flags, 1, options.min_speck_area);
  remove_small_components(mesh, topo, flags, 0, options.min_hole_area);
  return flags;
}

}  // namespace orthoset
