#include "orthoset/segmentation/seeds_from_labels.hpp"

#include <algorithm>
#include <map>

#include "orthoset/segmentation/edge_distance.hpp"
#include "orthoset/segmentation/welding.hpp"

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

std::vector<LabelledSeed> seeds_from_labels(const Mesh& mesh, std::span<const int> labels) {
  const WeldedMesh w = weld_duplicate_vertices(mesh);
  if (w.merged == 0) return central_vertices(mesh, MeshTopology(mesh), labels);
  const auto nw = static_cast<size_t>(w.mesh.num_vertices());
  // The label of each welded vertex: the one most of its copies carry, a tie to the smallest.
  std::vector<std::map<int, int>> votes(nw);
  for (size_t v = 0; v < w.to_welded.size() && v < labels.size(); ++v)
    ++votes[static_cast<size_t>(w.to_welded[v])][labels[v]];
  std::vector<int> welded_labels(nw, 0);
  for (size_t u = 0; u < nw; ++u) {
    int best = 0;
    for (const auto& [label, count] : votes[u])
      if (count > best) best = count, welded_labels[u] = label;  // ascending labels: a tie keeps the smaller
  }
  std::vector<LabelledSeed> out = central_vertices(w.mesh, MeshTopology(w.mesh), welded_labels);
  for (LabelledSeed& s : out) {
    int first = -1, own = -1;
    for (size_t v = 0; v < w.to_welded.size() && own < 0; ++v)
      if (w.to_welded[v] == s.vertex) {
        if (first < 0) first = static_cast<int>(v);
        if (v < labels.size() && labels[v] == s.label) own = static_cast<int>(v);
      }
    s.vertex = own >= 0 ? own : first;
  }
  return out;
}

}  // namespace orthoset
