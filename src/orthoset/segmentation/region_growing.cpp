#include "orthoset/segmentation/region_growing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

struct Item {
  double level;
  int rank;  // tie-break at equal levels: 0 gingiva onto a ridge, 1 tooth onto a ridge, 2 any other step
  double dist;
  int vertex, label, origin;
  double radius;       // the origin seed's tooth_radius (mm)
  double free_radius;  // the origin seed's tooth_free_radius (mm)
  bool operator>(const Item& o) const {
    if (level != o.level) return level > o.level;
    if (rank != o.rank) return rank > o.rank;
    return dist > o.dist;
  }
};

// `free_list`: the vertices flagged in is_free (empty: all of them, a full run).
void flood(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
           std::span<const Seed> seeds, const std::vector<char>& is_free, std::span<const int> free_list,
           GrowthState& st, const GrowingOptions& options) {
  const int n = topo.num_vertices();
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  std::vector<char> done(static_cast<size_t>(n), 0);
  auto level_of = [&](int v) { return std::floor(barrier[static_cast<size_t>(v)] / options.level_step); };
  for (const Seed& s : seeds) {
    if (s.vertex < 0 || s.vertex >= n) throw InvalidInput("region growing: a seed vertex is out of range");
    if (!is_free[static_cast<size_t>(s.vertex)]) continue;
    heap.push({0.0, 2, 0.0, s.vertex, s.label, s.vertex, s.radius > 0 ? s.radius : options.tooth_radius,
               s.free_radius >= 0 ? s.free_radius : options.tooth_free_radius});
  }
  auto radii_of = [&](int origin) {
    for (const Seed& s : seeds)
      if (s.vertex == origin)
        return std::pair{s.radius > 0 ? s.radius : options.tooth_radius,
                         s.free_radius >= 0 ? s.free_radius : options.tooth_free_radius};
    return std::pair{options.tooth_radius, options.tooth_free_radius};
  };
  // Unchanged vertices next to the free area re-emit their front.
  for (int f : free_list)
    for (int v : topo.vertex_neighbors(f)) {
      const auto vi = static_cast<size_t>(v);
      if (is_free[vi] || st.labels[vi] < 0 || done[vi]) continue;
      done[vi] = 1;
      const auto [radius, free_radius] =
          st.labels[vi] > 0 ? radii_of(st.origin[vi]) : std::pair{0.0, options.tooth_free_radius};
      heap.push({st.level[vi], 2, st.dist[vi], v, st.labels[vi], st.origin[vi], radius, free_radius});
    }
  while (!heap.empty()) {
    const Item it = heap.top();
    heap.pop();
    const auto v = static_cast<size_t>(it.vertex);
    if (is_free[v]) {
      if (done[v]) continue;
      done[v] = 1;
      st.labels[v] = it.label;
      st.level[v] = it.level;
      st.dist[v] = it.dist;
      st.origin[v] = it.origin;
    }
    for (int w : topo.vertex_neighbors(it.vertex)) {
      const auto wi = static_cast<size_t>(w);
      if (done[wi] || !is_free[wi]) continue;
      const double d = it.dist + (mesh.positions[wi] - mesh.positions[v]).norm() *
                                     (1.0 + options.concavity_weight * 0.5 * (barrier[v] + barrier[wi]));
      double lvl = it.level;
      if (it.label == 0 || d > it.free_radius) lvl = std::max(lvl, level_of(w));
      if (it.label != 0) {
        const double reach =
            options.euclidean_size
                ? (mesh.positions[wi] - mesh.positions[static_cast<size_t>(it.origin)]).norm()
                : d;
        if (reach > it.radius)
          lvl = std::max(lvl, std::floor((reach - it.radius) * options.size_slope / options.level_step));
      }
      // Ridge rule (see the header): a front stepping from a flat vertex onto a vertex whose own barrier
      // sets the level wins a tie of levels there, the gingiva before a tooth.
      const bool ridge = lvl > it.level && lvl == level_of(w) && barrier[v] < options.ridge_entry;
      int rank = 2;
      if (ridge && it.label == 0 && options.gingiva_takes_ridges) rank = 0;
      if (ridge && it.label != 0 && options.teeth_take_ridges) rank = 1;
      heap.push({lvl, rank, d, w, it.label, it.origin, it.radius, it.free_radius});
    }
  }
}

}  // namespace

GrowthState grow_regions(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                         std::span<const Seed> seeds, const GrowingOptions& options) {
  const auto n = static_cast<size_t>(topo.num_vertices());
  GrowthState st{std::vector<int>(n, -1), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
                 std::vector<int>(n, -1)};
  const std::vector<char> is_free(n, 1);
  flood(mesh, topo, barrier, seeds, is_free, {}, st, options);
  return st;
}

void regrow_regions(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                    std::span<const Seed> seeds, const std::vector<char>& free_mask, GrowthState& state,
                    const GrowingOptions& options) {
  std::vector<int> free_list;
  for (size_t v = 0; v < free_mask.size(); ++v)
    if (free_mask[v]) {
      state.labels[v] = -1;
      free_list.push_back(static_cast<int>(v));
    }
  flood(mesh, topo, barrier, seeds, free_mask, free_list, state, options);
}

}  // namespace orthoset
