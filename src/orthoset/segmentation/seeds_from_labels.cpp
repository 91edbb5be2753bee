#include "orthoset/segmentation/seeds_from_labels.hpp"

#include <limits>
#include <map>
#include <queue>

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
  // Multi-source Dijkstra from every outline vertex of the chosen pieces, staying inside the piece.
  std::vector<double> dist(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (int v = 0; v < n; ++v) {
    const int c = comp[static_cast<size_t>(v)];
    if (c < 0 || !chosen[static_cast<size_t>(c)]) continue;
    bool outline = topo.is_boundary_vertex(v);
    for (int w : topo.vertex_neighbors(v)) outline = outline || comp[static_cast<size_t>(w)] != c;
    if (outline) {
      dist[static_cast<size_t>(v)] = 0;
      heap.emplace(0.0, v);
    }
  }
  while (!heap.empty()) {
    auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[static_cast<size_t>(v)]) continue;
    for (int w : topo.vertex_neighbors(v)) {
      if (comp[static_cast<size_t>(w)] != comp[static_cast<size_t>(v)]) continue;
      const double nd =
          d + (mesh.positions[static_cast<size_t>(w)] - mesh.positions[static_cast<size_t>(v)]).norm();
      if (nd < dist[static_cast<size_t>(w)]) {
        dist[static_cast<size_t>(w)] = nd;
        heap.emplace(nd, w);
      }
    }
  }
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
