// Distances along the surface's edges (mm) from a set of source vertices: multi-source Dijkstra.
#pragma once

#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

/// mm from the nearest vertex where `source(v)` holds, along edges (v, w) where `joins(v, w)` holds; infinity
/// where no such path exists. Sources are pushed in vertex order, so ties break the same way on every run.
template <class Source, class Joins>
std::vector<double> edge_distance(const Mesh& mesh, const MeshTopology& topo, Source source, Joins joins) {
  const auto n = static_cast<size_t>(topo.num_vertices());
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (size_t v = 0; v < n; ++v)
    if (source(static_cast<int>(v))) dist[v] = 0, heap.emplace(0.0, static_cast<int>(v));
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[static_cast<size_t>(v)]) continue;
    for (int w : topo.vertex_neighbors(v)) {
      if (!joins(v, w)) continue;
      const double nd =
          d + (mesh.positions[static_cast<size_t>(w)] - mesh.positions[static_cast<size_t>(v)]).norm();
      if (nd < dist[static_cast<size_t>(w)]) dist[static_cast<size_t>(w)] = nd, heap.emplace(nd, w);
    }
  }
  return dist;
}

}  // namespace orthoset
