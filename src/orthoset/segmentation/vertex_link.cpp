#include "orthoset/segmentation/vertex_link.hpp"

namespace orthoset {
namespace {

int find_root(std::array<int, kMaxLinkSize>& parent, int i) {
  while (parent[static_cast<size_t>(i)] != i)
    i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
  return i;
}

}  // namespace

int vertex_link_runs(const MeshTopology& topo, const std::vector<char>& flags, int v,
                     std::array<int, kMaxLinkSize>& run) {
  const auto nbrs = topo.vertex_neighbors(v);
  const int k = static_cast<int>(nbrs.size());
  if (k == 0 || k > kMaxLinkSize) return 0;
  for (int i = 0; i < k; ++i) run[static_cast<size_t>(i)] = i;
  auto index_of = [&](int w) {
    for (int i = 0; i < k; ++i)
      if (nbrs[static_cast<size_t>(i)] == w) return i;
    return -1;
  };
  // Link edges: the edge opposite v in every incident face joins two neighbours of the same kind.
  for (int f : topo.vertex_faces(v)) {
    // A face of v has at most one edge without v (v once: the opposite edge; v twice: none).
    int other[2], n_other = 0;
    for (int c = 0; c < 3 && n_other == 0; ++c) {
      const auto ev = topo.edge_vertices(topo.face_edge(f, c));
      if (ev[0] != v && ev[1] != v) other[0] = ev[0], other[1] = ev[1], n_other = 2;
    }
    if (n_other != 2 || flags[static_cast<size_t>(other[0])] != flags[static_cast<size_t>(other[1])])
      continue;
    const int a = index_of(other[0]), b = index_of(other[1]);
    if (a < 0 || b < 0) continue;
    const int ra = find_root(run, a), rb = find_root(run, b);
    if (ra != rb) run[static_cast<size_t>(ra)] = rb;
  }
  for (int i = 0; i < k; ++i) run[static_cast<size_t>(i)] = find_root(run, i);
  return k;
}

}  // namespace orthoset
