#include "orthoset/segmentation/region_growing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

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
  const Seed*
      seed;  // the origin seed when it has a metric or a cell (Seed::metric, cell_scale), else nullptr
  bool operator>(const Item& o) const {
    if (level != o.level) return level > o.level;
    if (rank != o.rank) return rank > o.rank;
    return dist > o.dist;
  }
};

// n values all `init` for one flood: a full run fills `full`; a local run takes the per-thread `local`,
// which its caller leaves all `init` again before it returns.
std::vector<char>& scratch_array(std::vector<char>& local, std::vector<char>& full, bool is_local, int n,
                                 char init) {
  if (!is_local) {
    full.assign(static_cast<size_t>(n), init);
    return full;
  }
  if (local.size() != static_cast<size_t>(n)) local.assign(static_cast<size_t>(n), init);
  return local;
}

// `free_list`: the vertices flagged in is_free (empty: all of them, a full run).
// Returns, for a local run, the unchanged vertices next to the free area whose state no longer follows
// from their neighbours' (see regrow_regions).
std::vector<int> flood(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                       std::span<const Seed> seeds, const std::vector<char>& is_free,
                       std::span<const int> free_list, GrowthState& st, const GrowingOptions& options) {
  const int n = topo.num_vertices();
  const bool local = !free_list.empty();
  // A min-heap on a per-thread vector (empty between calls, so a local run does not allocate it); the
  // same operations as std::priority_queue's (push_heap / pop_heap), so the same order of equal keys.
  thread_local std::vector<Item> heap;
  heap.clear();
  auto push = [&](const Item& item) {
    heap.push_back(item);
    std::push_heap(heap.begin(), heap.end(), std::greater<>{});
  };
  // done: a full run allocates it; a local one takes a per-thread array kept all zero between calls.
  thread_local std::vector<char> local_done;
  std::vector<char> full_done;
  std::vector<char>& done = scratch_array(local_done, full_done, local, n, 0);
  thread_local std::vector<int> boundary;  // non-free vertices flagged in done (reset at the end)
  boundary.clear();
  // The best key pushed so far for each free vertex (level and dist in st, rank here): a push that
  // cannot win is left out, which keeps the heap small. rank: per-thread array, all 3 between calls.
  thread_local std::vector<char> local_rank;
  std::vector<char> full_rank;
  std::vector<char>& best_rank = scratch_array(local_rank, full_rank, local, n, 3);
  constexpr double kNever = std::numeric_limits<double>::infinity();
  if (free_list.empty())
    std::fill(st.level.begin(), st.level.end(), kNever);
  else
    for (int v : free_list) st.level[static_cast<size_t>(v)] = kNever;
  // Pushes (level, rank, dist) for w unless w already has a key at least as good.
  auto better = [&](size_t w, double lvl, int rank, double d) {
    const double bl = st.level[w];
    if (lvl > bl) return false;
    if (lvl == bl && (rank > best_rank[w] || (rank == best_rank[w] && d >= st.dist[w]))) return false;
    st.level[w] = lvl;
    st.dist[w] = d;
    best_rank[w] = static_cast<char>(rank);
    return true;
  };
  auto level_of = [&](int v) { return std::floor(barrier[static_cast<size_t>(v)] / options.level_step); };
  // A length as the origin seed counts it (Seed::metric).
  auto length = [](const Seed* shape, const Vec3& e) {
    return shape ? std::sqrt(std::max(0.0, e.dot(shape->metric * e))) : e.norm();
  };
  auto shape_of = [](const Seed& s) { return s.label > 0 && !s.metric.isZero(0) ? &s : nullptr; };
  // The origin seed an item carries: one with a metric or a cell (else plain lengths, no cell).
  auto shaped = [&](const Seed& s) {
    return shape_of(s) || (s.label > 0 && s.cell_scale > 0) ? &s : nullptr;
  };
  // The level a front of `cell`'s tooth needs at p by the cell rule (0 inside its cell; see the header).
  auto cell_level = [&](const Seed* cell, const Seed* shape, const Vec3& p, const Vec3& from) {
    const double own = length(shape, p - from);
    double excess = 0;
    for (const CellRival& r : cell->rivals)
      if (r.scale > 0)
        excess = std::max(excess, own - (1.0 + options.cell_margin) * cell->cell_scale / r.scale *
                                            length(shape, p - r.position));
    return excess > 0 ? std::floor(excess * options.cell_slope / options.level_step) : 0.0;
  };
  // A seed's fronts start at its vertex and, for a tooth, at its centre vertex (Seed::centre_vertex).
  auto origins = [](const Seed& s) {
    return std::array<int, 2>{s.vertex, s.label > 0 ? s.centre_vertex : -1};
  };
  auto free_of = [&](const Seed& s) {
    return s.free_radius >= 0 ? s.free_radius : options.tooth_free_radius;
  };
  for (const Seed& s : seeds)
    for (const int o : origins(s)) {
      if (o == -1 && o != s.vertex) continue;  // no centre vertex
      if (o < 0 || o >= n) throw InvalidInput("region growing: a seed vertex is out of range");
      if (!is_free[static_cast<size_t>(o)]) continue;
      if (!better(static_cast<size_t>(o), 0.0, 2, 0.0)) continue;
      push({0.0, 2, 0.0, o, s.label, o, s.radius > 0 ? s.radius : options.tooth_radius, free_of(s),
            shaped(s)});
    }
  // The tooth seeds' radii, for the fronts re-emitted from unchanged vertices (found by origin).
  struct Radii {
    double radius, free_radius;
    const Seed* seed;
  };
  thread_local std::vector<std::pair<int, Radii>> tooth_radii;
  tooth_radii.clear();
  for (const Seed& s : seeds)
    if (s.label > 0)
      for (const int o : origins(s))
        if (o >= 0)
          tooth_radii.push_back({o, {s.radius > 0 ? s.radius : options.tooth_radius, free_of(s), shaped(s)}});
  std::sort(tooth_radii.begin(), tooth_radii.end(), [](const auto& a, const auto& b) {
    return std::tuple{a.first, a.second.radius, a.second.free_radius} <
           std::tuple{b.first, b.second.radius, b.second.free_radius};
  });
  auto radii_of = [&](int origin) {
    const auto it = std::lower_bound(tooth_radii.begin(), tooth_radii.end(), origin,
                                     [](const auto& e, int o) { return e.first < o; });
    if (it != tooth_radii.end() && it->first == origin) return it->second;
    return Radii{options.tooth_radius, options.tooth_free_radius, nullptr};
  };
  // The wall rule's rise (levels): at least one, else wall_yield_margin's worth.
  const double yield_levels = std::max(1.0, std::ceil(options.wall_yield_margin / options.level_step));
  auto gum_radii = [&] { return Radii{0.0, options.tooth_free_radius, nullptr}; };
  // One step of a front (level, dist, label, origin, radii of its seed) from v to w: (level, rank, dist).
  auto step = [&](double level, double dist, int label, int origin, double radius, double free_radius,
                  const Seed* seed, size_t v, size_t wi) {
    const Seed* shape = seed ? shape_of(*seed) : nullptr;
    const double d = dist + length(shape, mesh.positions[wi] - mesh.positions[v]) *
                                (1.0 + options.concavity_weight * 0.5 * (barrier[v] + barrier[wi]));
    double lvl = level;
    const int w = static_cast<int>(wi);
    const bool outside_free = d > free_radius;
    if (label == 0 || outside_free || barrier[wi] == options.painted_wall) lvl = std::max(lvl, level_of(w));
    // Wall rule (see the header): beyond its free disk and wall_yield_radius a tooth crosses a wall one
    // level above the wall's own, so the gingiva, crossing one there too, wins the cell behind it.
    if (label != 0 && outside_free && options.teeth_yield_at_walls && d > options.wall_yield_radius &&
        barrier[wi] >= options.wall && barrier[wi] != options.painted_wall)
      lvl = std::max(lvl, level_of(w) + yield_levels);
    if (label != 0) {
      const double reach =
          options.euclidean_size
              ? length(shape, mesh.positions[wi] - mesh.positions[static_cast<size_t>(origin)])
              : d;
      if (reach > radius)
        lvl = std::max(lvl, std::floor((reach - radius) * options.size_slope / options.level_step));
      if (seed && seed->cell_scale > 0)
        lvl = std::max(
            lvl, cell_level(seed, shape, mesh.positions[wi], mesh.positions[static_cast<size_t>(origin)]));
    }
    // Ridge rule (see the header): a front stepping from a flat vertex onto a vertex whose own barrier
    // sets the level wins a tie of levels there, the gingiva before a tooth.
    const bool ridge = lvl > level && lvl == level_of(w) && barrier[v] < options.ridge_entry;
    int rank = 2;
    if (ridge && label == 0 && options.gingiva_takes_ridges) rank = 0;
    if (ridge && label != 0 && options.teeth_take_ridges) rank = 1;
    return std::tuple{lvl, rank, d};
  };
  // Unchanged vertices next to the free area re-emit their front.
  for (int f : free_list)
    for (int v : topo.vertex_neighbors(f)) {
      const auto vi = static_cast<size_t>(v);
      if (is_free[vi] || st.labels[vi] < 0 || done[vi]) continue;
      done[vi] = 1;
      boundary.push_back(v);
      const Radii r = st.labels[vi] > 0 ? radii_of(st.origin[vi]) : gum_radii();
      push({st.level[vi], 2, st.dist[vi], v, st.labels[vi], st.origin[vi], r.radius, r.free_radius, r.seed});
    }
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>{});
    const Item it = heap.back();
    heap.pop_back();
    // The flood waits on memory: the next vertex to pop is most often the heap's top now, so its
    // neighbour list is fetched while this one's neighbours are stepped to (a hint only).
    if (!heap.empty()) __builtin_prefetch(topo.vertex_neighbors(heap.front().vertex).data());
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
      const auto [lvl, rank, d] =
          step(it.level, it.dist, it.label, it.origin, it.radius, it.free_radius, it.seed, v, wi);
      if (better(wi, lvl, rank, d))
        push({lvl, rank, d, w, it.label, it.origin, it.radius, it.free_radius, it.seed});
    }
  }
  for (int v : boundary) done[static_cast<size_t>(v)] = 0;
  for (int v : free_list) done[static_cast<size_t>(v)] = 0, best_rank[static_cast<size_t>(v)] = 3;
  // Consistency of the unchanged vertices next to the free area: each must hold the best key its
  // neighbours offer it now (as in a full run), unless it is a seed.
  std::vector<int> inconsistent;
  if (!free_list.empty() && !seeds.empty()) {
    thread_local std::vector<int> seed_vertices;
    seed_vertices.clear();
    for (const Seed& s : seeds)
      for (const int o : origins(s))
        if (o >= 0) seed_vertices.push_back(o);
    std::sort(seed_vertices.begin(), seed_vertices.end());
    for (int w : boundary) {
      const auto wi = static_cast<size_t>(w);
      if (std::binary_search(seed_vertices.begin(), seed_vertices.end(), w)) continue;
      bool found = false;
      std::tuple<double, int, double> best{};
      int best_label = -1, best_origin = -1;
      for (int u : topo.vertex_neighbors(w)) {
        const auto ui = static_cast<size_t>(u);
        if (st.labels[ui] < 0) continue;
        const Radii r = st.labels[ui] > 0 ? radii_of(st.origin[ui]) : gum_radii();
        const auto key = step(st.level[ui], st.dist[ui], st.labels[ui], st.origin[ui], r.radius,
                              r.free_radius, r.seed, ui, wi);
        if (!found || key < best)
          found = true, best = key, best_label = st.labels[ui], best_origin = st.origin[ui];
      }
      if (!found || std::get<0>(best) != st.level[wi] || std::get<2>(best) != st.dist[wi] ||
          best_label != st.labels[wi] || best_origin != st.origin[wi])
        inconsistent.push_back(w);
    }
  }
  // A free vertex no front reached keeps no key.
  if (free_list.empty()) {
    for (size_t v = 0; v < st.level.size(); ++v)
      if (st.labels[v] < 0) st.level[v] = 0, st.dist[v] = 0;
  } else {
    for (int v : free_list)
      if (st.labels[static_cast<size_t>(v)] < 0)
        st.level[static_cast<size_t>(v)] = 0, st.dist[static_cast<size_t>(v)] = 0;
  }
  return inconsistent;
}

}  // namespace

bool same_growth(const Seed& a, const Seed& b) {
  bool same = a.radius == b.radius && a.free_radius == b.free_radius && a.metric == b.metric &&
              a.cell_scale == b.cell_scale && a.centre_vertex == b.centre_vertex;
  for (size_t k = 0; same && k < a.rivals.size(); ++k)
    same = a.rivals[k].position == b.rivals[k].position && a.rivals[k].scale == b.rivals[k].scale;
  return same;
}

GrowthState grow_regions(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                         std::span<const Seed> seeds, const GrowingOptions& options) {
  const auto n = static_cast<size_t>(topo.num_vertices());
  GrowthState st{std::vector<int>(n, -1), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
                 std::vector<int>(n, -1)};
  const std::vector<char> is_free(n, 1);
  flood(mesh, topo, barrier, seeds, is_free, {}, st, options);
  return st;
}

std::vector<int> regrow_regions(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                                std::span<const Seed> seeds, const std::vector<char>& free_mask,
                                GrowthState& state, const GrowingOptions& options) {
  std::vector<int> free_list;
  for (size_t v = 0; v < free_mask.size(); ++v)
    if (free_mask[v]) free_list.push_back(static_cast<int>(v));
  return regrow_regions(mesh, topo, barrier, seeds, free_mask, free_list, state, options);
}

std::vector<int> regrow_regions(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                                std::span<const Seed> seeds, const std::vector<char>& free_mask,
                                std::span<const int> free_list, GrowthState& state,
                                const GrowingOptions& options) {
  if (free_list.empty()) return {};
  for (int v : free_list) state.labels[static_cast<size_t>(v)] = -1;
  return flood(mesh, topo, barrier, seeds, free_mask, free_list, state, options);
}

}  // namespace orthoset
