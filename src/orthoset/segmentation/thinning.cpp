#include "orthoset/segmentation/thinning.hpp"

#include <array>
#include <queue>

#include "orthoset/segmentation/vertex_link.hpp"

namespace orthoset {

bool is_simple_vertex(const MeshTopology& topo, const std::vector<char>& region, int v) {
  std::array<int, kMaxLinkSize> run;
  const int k = vertex_link_runs(topo, region, v, run);
  if (k == 0) return false;
  const auto nbrs = topo.vertex_neighbors(v);
  int in_runs = 0, out_runs = 0;
  for (int i = 0; i < k; ++i)
    if (run[static_cast<size_t>(i)] == i)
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
