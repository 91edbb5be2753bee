#include "orthoset/segmentation/feature_region.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "orthoset/mesh/measures.hpp"
#include "orthoset/segmentation/vertex_link.hpp"

namespace orthoset {

int fill_collar_gaps(const Mesh& mesh, const MeshTopology& topo, std::vector<char>& flags,
                     std::span<const double> vertex_area, const FeatureOptions& options) {
  if (options.collar_min_extent <= 0) return 0;
  const int n = topo.num_vertices();
  // Per gap: each run of non-band neighbours starts a search (breadth first, in lockstep, over vertices
  // outside the band and other than the gap); searches that meet are one side. A side whose searches all
  // run out before it exceeds collar_max_area is closed off by the gap.
  std::vector<int> stamp(static_cast<size_t>(n), 0), owner(static_cast<size_t>(n), -1);
  int current = 0;
  std::array<int, kMaxLinkSize> run;
  std::vector<int> group;
  std::vector<std::vector<int>> queue;
  std::vector<size_t> head;
  std::vector<double> group_area;
  std::vector<int> to_fill;
  std::vector<double> dist(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> touched;
  for (int g = 0; g < n; ++g) {
    if (flags[static_cast<size_t>(g)] || topo.is_boundary_vertex(g) ||
        vertex_link_runs(topo, flags, g, run) == 0)
      continue;
    const auto nbrs = topo.vertex_neighbors(g);
    // Roots of band runs and of outside runs.
    std::vector<int> band_roots, out_roots;
    for (size_t i = 0; i < nbrs.size(); ++i) {
      auto& roots = flags[static_cast<size_t>(nbrs[i])] ? band_roots : out_roots;
      if (std::find(roots.begin(), roots.end(), run[i]) == roots.end()) roots.push_back(run[i]);
    }
    if (band_roots.size() < 2 || out_roots.size() < 2) continue;
    ++current;
    stamp[static_cast<size_t>(g)] = current;
    owner[static_cast<size_t>(g)] = -1;
    const size_t m = out_roots.size();
    queue.assign(m, {});
    head.assign(m, 0);
    group.resize(m);
    group_area.assign(m, 0.0);
    for (size_t s = 0; s < m; ++s) group[s] = static_cast<int>(s);
    auto group_of = [&](int s) {
      while (group[static_cast<size_t>(s)] != s) s = group[static_cast<size_t>(s)];
      return s;
    };
    auto claim = [&](int v, int s) {
      stamp[static_cast<size_t>(v)] = current;
      owner[static_cast<size_t>(v)] = s;
      queue[static_cast<size_t>(s)].push_back(v);
      group_area[static_cast<size_t>(group_of(s))] += vertex_area[static_cast<size_t>(v)];
    };
    for (size_t i = 0; i < nbrs.size(); ++i)
      if (!flags[static_cast<size_t>(nbrs[i])]) {
        const auto s =
            static_cast<int>(std::find(out_roots.begin(), out_roots.end(), run[i]) - out_roots.begin());
        if (stamp[static_cast<size_t>(nbrs[i])] != current) claim(nbrs[i], s);
      }
    int closed = -1;  // the group found closed off
    for (bool active = true; active && closed < 0;) {
      active = false;
      for (size_t s = 0; s < m && closed < 0; ++s) {
        const int gs = group_of(static_cast<int>(s));
        if (group_area[static_cast<size_t>(gs)] > options.collar_max_area) continue;  // too big: stops
        if (head[s] == queue[s].size()) continue;
        active = true;
        const int v = queue[s][head[s]++];
        for (int w : topo.vertex_neighbors(v)) {
          const auto wi = static_cast<size_t>(w);
          if (flags[wi]) continue;
          if (stamp[wi] != current) {
            claim(w, static_cast<int>(s));
            continue;
          }
          if (owner[wi] < 0) continue;  // the gap
          const int go = group_of(owner[wi]), gn = group_of(static_cast<int>(s));
          if (go != gn) {
            group[static_cast<size_t>(go)] = gn;
            group_area[static_cast<size_t>(gn)] += group_area[static_cast<size_t>(go)];
          }
        }
      }
      // A group all of whose searches have run out, while another group remains: closed off.
      for (size_t s = 0; s < m && closed < 0; ++s) {
        const int gs = group_of(static_cast<int>(s));
        if (gs != static_cast<int>(s) || group_area[s] > options.collar_max_area) continue;
        bool done = true, alone = true;
        for (size_t q = 0; q < m; ++q) {
          if (group_of(static_cast<int>(q)) != gs)
            alone = false;
          else if (head[q] != queue[q].size())
            done = false;
        }
        if (done && !alone) closed = gs;
      }
    }
    if (closed < 0) continue;
    const double area = group_area[static_cast<size_t>(closed)];
    if (area < options.min_hole_area) continue;
    // The side's extent: the longest shortest path from the gap within it (mm).
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    touched.clear();
    auto in_side = [&](int w) {
      return stamp[static_cast<size_t>(w)] == current && owner[static_cast<size_t>(w)] >= 0 &&
             group_of(owner[static_cast<size_t>(w)]) == closed;
    };
    for (int w : nbrs)
      if (in_side(w)) {
        const double d =
            (mesh.positions[static_cast<size_t>(w)] - mesh.positions[static_cast<size_t>(g)]).norm();
        if (d < dist[static_cast<size_t>(w)]) {
          if (std::isinf(dist[static_cast<size_t>(w)])) touched.push_back(w);
          dist[static_cast<size_t>(w)] = d;
          heap.emplace(d, w);
        }
      }
    double extent = 0;
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (d > dist[static_cast<size_t>(v)]) continue;
      extent = std::max(extent, d);
      for (int w : topo.vertex_neighbors(v)) {
        if (!in_side(w)) continue;
        const double dw =
            d + (mesh.positions[static_cast<size_t>(w)] - mesh.positions[static_cast<size_t>(v)]).norm();
        if (dw < dist[static_cast<size_t>(w)]) {
          if (std::isinf(dist[static_cast<size_t>(w)])) touched.push_back(w);
          dist[static_cast<size_t>(w)] = dw;
          heap.emplace(dw, w);
        }
      }
    }
    for (int w : touched) dist[static_cast<size_t>(w)] = std::numeric_limits<double>::infinity();
    if (extent >= options.collar_min_extent && area <= options.collar_max_width * extent)
      to_fill.push_back(g);
  }
  for (int g : to_fill) flags[static_cast<size_t>(g)] = 1;
  return static_cast<int>(to_fill.size());
}

std::vector<double> vertex_areas(const Mesh& mesh) {
  std::vector<double> a(mesh.positions.size(), 0.0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double third = face_area(mesh, f) / 3.0;
    for (int v : mesh.faces[static_cast<size_t>(f)]) a[static_cast<size_t>(v)] += third;
  }
  return a;
}

int remove_small_components(std::span<const double> area, const MeshTopology& topo, std::vector<char>& flags,
                            char value, double min_area) {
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
  const std::vector<double> area = vertex_areas(mesh);
  remove_small_components(area, topo, flags, 1, options.min_speck_area);
  remove_small_components(area, topo, flags, 0, options.min_hole_area);
  if (options.collar_min_extent > 0) fill_collar_gaps(mesh, topo, flags, area, options);
  return flags;
}

}  // namespace orthoset
