#include "orthoset/segmentation/thinning.hpp"

#include <array>
#include <queue>

namespace orthoset {
namespace {

constexpr int kMaxLink = 64;

int find_root(std::array<int, kMaxLink>& parent, int i) {
  while (parent[static_cast<size_t>(i)] != i)
    i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
  return i;
}

}  // namespace

bool is_simple_vertex(const MeshTopology& topo, const std::vector<char>& region, int v) {
  const auto nbrs = topo.vertex_neighbors(v);
  const int k = static_cast<int>(nbrs.size());
  if (k == 0 || k > kMaxLink) return false;
  std::array<int, kMaxLink> parent{};
  for (int i = 0; i < k; ++i) parent[static_cast<size_t>(i)] = i;
  auto index_of = [&](int w) {
    for (int i = 0; i < k; ++i)
      if (nbrs[static_cast<size_t>(i)] == w) return i;
    return -1;
  };
  // Link edges: the edge opposite v in every incident face joins two neighbours of the same kind.
  for (int f : topo.vertex_faces(v)) {
    int other[2], n_other = 0;
    for (int c = 0; c < 3; ++c) {
      const int e = topo.face_edge(f, c);
      const auto ev = topo.edge_vertices(e);
      if (ev[0] != v && ev[1] != v) {
        other[0] = ev[0], other[1] = ev[1], n_other = 2;
      }
    }
    if (n_other != 2) continue;
    const int a = index_of(other[0]), b = index_of(other[1]);
    if (a < 0 || b < 0) continue;
    if (region[static_cast<size_t>(other[0])] != region[static_cast<size_t>(other[1])]) continue;
    const int ra = find_root(parent, a), rb = find_root(parent, b);
    if (ra != rb) parent[static_cast<size_t>(ra)] = rb;
  }
  int in_runs = 0, out_runs = 0;
  for (int i = 0; i < k; ++i)
    if (find_root(parent, i) == i)
      (region[static_cast<size_t>(nbrs[static_cast<size_t>(i)])] ? in_runs : out_runs)++;
  return in_runs == 1 && out_runs == 1;
}

int thin_region(const MeshTopology& topo, std::span<const double> priority, std::vector<char>& region,
                const std::vector<char>* movable) {
  using Item = std::pair<double, int>;  // max-heap on priority: least concave first
  std::priority_queue<Item> heap;
  const int n = topo.num_vertices();
  auto is_border = [&](int v) {
    for (int w : topo.vertex_neighbors(v))
      if (!region[static_cast<size_t>(w)]) return true;
    return false;
  };
  auto can_move = [&](int v) { return !movable || (*movable)[static_cast<size_t>(v)]; };
  for (int v = 0; v < n; ++v)
    if (region[static_cast<size_t>(v)] && can_move(v) && is_border(v))
      heap.emplace(priority[static_cast<size_t>(v)], v);
  int removed = 0;
  while (!heap.empty()) {
    const int v = heap.top().second;
    heap.pop();
    if (!region[static_cast<size_t>(v)] || !is_simple_vertex(topo, region, v)) continue;
    region[static_cast<size_t>(v)] = 0;
    ++removed;
    for (int w : topo.vertex_neighbors(v))
      if (region[static_cast<size_t>(w)] && can_move(w)) heap.emplace(priority[static_cast<size_t>(w)], w);
  }
  return removed;
}

}  // namespace orthoset
