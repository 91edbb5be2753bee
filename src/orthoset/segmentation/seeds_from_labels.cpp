#include "orthoset/segmentation/seeds_from_labels.hpp"

#include <map>

#include "orthoset/segmentation/edge_distance.hpp"

namespace orthoset {

std::vector<LabelledSeed> central_vertices(const Mesh& mesh, const MeshTopology& topo,
                                           std::span<const int> labels) {
  const int n = topo.num_vertices();
  // Largest connected piece per label.
  std::vector<int> comp(static_cast<size_t>(n), -1);
  std::map<int, std::pair<int, int>> best;  // label -> (size, component id)
  std::vector<int> stack;
  int ncomp = 0;
  for (int s = 0; s < n; ++s) {
    const int lab = labels[static_cast<size_t>(s)];
    if (lab == 0 || comp[static_cast<size_t>(s)] >= 0) continue;
    int size = 0;
    stack.assign(1, s);
    comp[static_cast<size_t>(s)] = ncomp;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      ++size;
      for (int w : topo.vertex_neighbors(v))
        if (comp[static_cast<size_t>(w)] < 0 && labels[static_cast<size_t>(w)] == lab) {
          comp[static_cast<size_t>(w)] = ncomp;
          stack.push_back(w);
        }
    }
    auto it = best.find(lab);
    if (it == best.end() || size > it->second.first) best[lab] = {size, ncomp};
    ++ncomp;
  }
  std::vector<char> chosen(static_cast<size_t>(ncomp), 0);
  for (const auto& [lab, sc] : best) chosen[static_cast<size_t>(sc.second)] = 1;
  // Distance from every outline vertex of the chosen pieces, staying inside the piece.
  auto piece = [&](int v) { return comp[static_cast<size_t>(v)]; };
  const std::vector<double> dist = edge_distance(
      mesh, topo,
      [&](int v) {
        const int c = piece(v);
        if (c < 0 || !chosen[static_cast<size_t>(c)]) return false;
        bool outline = topo.is_boundary_vertex(v);
        for (int w : topo.vertex_neighbors(v)) outline = outline || piece(w) != c;
        return outline;
      },
      [&](int v, int w) { return piece(w) == piece(v); });
  std::vector<LabelledSeed> out;
  for (const auto& [lab, sc] : best) {
    LabelledSeed s{-1, lab};
    double top = -1;
    for (int v = 0; v < n; ++v)
      if (comp[static_cast<size_t>(v)] == sc.second && dist[static_cast<size_t>(v)] > top)
        top = dist[static_cast<size_t>(v)], s.vertex = v;
    out.push_back(s);
  }
  return out;
}

}  // namespace orthoset
