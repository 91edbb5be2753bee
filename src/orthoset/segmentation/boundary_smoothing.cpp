#include "orthoset/segmentation/boundary_smoothing.hpp"

#include <algorithm>
#include <limits>
#include <map>

namespace orthoset {
namespace {

// Relabels the piece `comp` (label `lab`) with the label most of its surroundings carry (`around`:
// label -> count; the first of equal counts wins). Returns true if it changed.
bool give_to_majority(const std::vector<int>& comp, const std::map<int, int>& around, int lab,
                      std::vector<int>& labels) {
  int best = lab, top = 0;
  for (const auto& [l, c] : around)
    if (c > top) top = c, best = l;
  if (best == lab) return false;
  for (int v : comp) labels[static_cast<size_t>(v)] = best;
  return true;
}

// Reassigns connected pieces of each label that contain no seed of that label. Returns true if changed.
bool reassign_islands(const MeshTopology& topo, std::span<const Seed> seeds, std::vector<int>& labels) {
  const int n = topo.num_vertices();
  std::vector<char> keep(static_cast<size_t>(n), 0);
  std::vector<int> stack;
  for (const Seed& s : seeds) {
    if (s.vertex < 0 || s.vertex >= n || labels[static_cast<size_t>(s.vertex)] != s.label ||
        keep[static_cast<size_t>(s.vertex)])
      continue;
    stack.assign(1, s.vertex);
    keep[static_cast<size_t>(s.vertex)] = 1;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : topo.vertex_neighbors(v))
        if (!keep[static_cast<size_t>(w)] && labels[static_cast<size_t>(w)] == s.label) {
          keep[static_cast<size_t>(w)] = 1;
          stack.push_back(w);
        }
    }
  }
  bool changed = false;
  std::vector<char> seen(static_cast<size_t>(n), 0);
  std::vector<int> comp;
  for (int s = 0; s < n; ++s) {
    if (keep[static_cast<size_t>(s)] || seen[static_cast<size_t>(s)]) continue;
    const int lab = labels[static_cast<size_t>(s)];
    comp.clear();
    stack.assign(1, s);
    seen[static_cast<size_t>(s)] = 1;
    std::map<int, int> around;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      comp.push_back(v);
      for (int w : topo.vertex_neighbors(v)) {
        const int lw = labels[static_cast<size_t>(w)];
        if (lw == lab) {
          if (!seen[static_cast<size_t>(w)] && !keep[static_cast<size_t>(w)]) {
            seen[static_cast<size_t>(w)] = 1;
            stack.push_back(w);
          }
        } else {
          ++around[lw];
        }
      }
    }
    changed = give_to_majority(comp, around, lab, labels) || changed;
  }
  return changed;
}

// Local form: only the pieces that hold a vertex of `region` are checked; a piece is left as soon as a seed
// of its label is found in it, so the cost follows the changed area, not the mesh.
bool reassign_islands_near(const MeshTopology& topo, const std::vector<int>& seed_label,
                           std::vector<int>& labels, std::span<const int> region) {
  const auto n = static_cast<size_t>(topo.num_vertices());
  enum : char { kUnseen, kQueued, kSeeded, kDone };
  std::vector<char> state(n, kUnseen);
  std::vector<int> stack, comp;
  bool changed = false;
  for (int s : region) {
    if (state[static_cast<size_t>(s)] != kUnseen) continue;
    const int lab = labels[static_cast<size_t>(s)];
    comp.clear();
    stack.assign(1, s);
    state[static_cast<size_t>(s)] = kQueued;
    std::map<int, int> around;
    bool seeded = false;
    while (!stack.empty() && !seeded) {
      const int v = stack.back();
      stack.pop_back();
      comp.push_back(v);
      seeded = seed_label[static_cast<size_t>(v)] == lab;
      for (int w : topo.vertex_neighbors(v)) {
        const int lw = labels[static_cast<size_t>(w)];
        char& sw = state[static_cast<size_t>(w)];
        if (lw == lab) {
          if (sw == kSeeded) seeded = true;  // reaches a piece already known to hold its seed
          if (sw == kUnseen) {
            sw = kQueued;
            stack.push_back(w);
          }
        } else {
          ++around[lw];
        }
      }
    }
    // A seeded piece is left as soon as its seed is found: what was reached is marked, so a later search
    // from another of its vertices stops on reaching it.
    const char mark = seeded ? kSeeded : kDone;
    for (int v : comp) state[static_cast<size_t>(v)] = mark;
    for (int v : stack) state[static_cast<size_t>(v)] = mark;
    if (seeded) continue;
    changed = give_to_majority(comp, around, lab, labels) || changed;
  }
  return changed;
}

// One majority sweep over `vertices` (see the header). Returns true if a label changed.
bool majority_sweep(const MeshTopology& topo, const std::vector<char>& is_seed, std::span<const int> vertices,
                    std::vector<int>& labels, std::vector<std::pair<int, int>>& updates) {
  updates.clear();
  for (int v : vertices) {
    if (is_seed[static_cast<size_t>(v)]) continue;
    const auto nb = topo.vertex_neighbors(v);
    const int own = labels[static_cast<size_t>(v)];
    bool mixed = false;
    for (int w : nb) mixed = mixed || labels[static_cast<size_t>(w)] != own;
    if (!mixed) continue;
    int best = own, top = 0;
    for (int w : nb) {
      const int l = labels[static_cast<size_t>(w)];
      if (l == own) continue;
      int c = 0;
      for (int u : nb) c += labels[static_cast<size_t>(u)] == l;
      if (c > top) top = c, best = l;
    }
    if (2 * top > static_cast<int>(nb.size())) updates.emplace_back(v, best);
  }
  for (const auto& [v, l] : updates) labels[static_cast<size_t>(v)] = l;
  return !updates.empty();
}

}  // namespace

void clean_labels(const MeshTopology& topo, std::span<const Seed> seeds, std::vector<int>& labels,
                  const SmoothingOptions& options, std::span<const int> region) {
  const int n = topo.num_vertices();
  for (int& l : labels)
    if (l < 0) l = 0;
  std::vector<char> is_seed(static_cast<size_t>(n), 0);
  std::vector<int> seed_label(static_cast<size_t>(n), -1);
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) {
      is_seed[static_cast<size_t>(s.vertex)] = 1;
      seed_label[static_cast<size_t>(s.vertex)] = s.label;
    }
  auto islands = [&] {
    return region.empty() ? reassign_islands(topo, seeds, labels)
                          : reassign_islands_near(topo, seed_label, labels, region);
  };
  for (int round = 0; round < 4 && islands(); ++round) {
  }
  std::vector<int> all;
  if (region.empty()) {
    all.resize(static_cast<size_t>(n));
    for (int v = 0; v < n; ++v) all[static_cast<size_t>(v)] = v;
  }
  const std::span<const int> sweep = region.empty() ? std::span<const int>(all) : region;
  std::vector<std::pair<int, int>> updates;
  for (int it = 0; it < options.iterations && majority_sweep(topo, is_seed, sweep, labels, updates); ++it) {
  }
  for (int round = 0; round < 2 && islands(); ++round) {
  }
}

void refine_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                     std::span<const Seed> seeds, std::vector<int>& labels, const GrowingOptions& growing,
                     const SmoothingOptions& options, std::span<const int> region) {
  if (options.band_rings <= 0) return;
  const int n = topo.num_vertices();
  std::vector<char> band(static_cast<size_t>(n), 0), allowed;
  if (!region.empty()) {
    allowed.assign(static_cast<size_t>(n), 0);
    for (int v : region) allowed[static_cast<size_t>(v)] = 1;
  }
  auto may = [&](int v) { return allowed.empty() || allowed[static_cast<size_t>(v)]; };
  std::vector<int> ring;
  auto consider = [&](int v) {
    for (int w : topo.vertex_neighbors(v))
      if (labels[static_cast<size_t>(w)] != labels[static_cast<size_t>(v)]) {
        band[static_cast<size_t>(v)] = 1;
        ring.push_back(v);
        return;
      }
  };
  if (region.empty())
    for (int v = 0; v < n; ++v) consider(v);
  else
    for (int v : region) consider(v);
  for (int r = 1; r < options.band_rings; ++r) {
    std::vector<int> next;
    for (int v : ring)
      for (int w : topo.vertex_neighbors(v))
        if (!band[static_cast<size_t>(w)] && may(w)) {
          band[static_cast<size_t>(w)] = 1;
          next.push_back(w);
        }
    ring.swap(next);
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) band[static_cast<size_t>(s.vertex)] = 0;
  GrowthState st{labels, std::vector<double>(static_cast<size_t>(n), 0.0),
                 std::vector<double>(static_cast<size_t>(n), 0.0), std::vector<int>(static_cast<size_t>(n))};
  for (int v = 0; v < n; ++v) st.origin[static_cast<size_t>(v)] = v;
  GrowingOptions o = growing;
  o.tooth_free_radius = 0;
  o.tooth_radius = std::numeric_limits<double>::infinity();
  regrow_regions(mesh, topo, barrier, {}, band, st, o);
  // A thin tooth that is all band can be flooded from its edges: such a tooth (left with less than
  // `min_kept` of its vertices) keeps its outline as it was.
  std::map<int, std::pair<int, int>> count;  // label -> (before, after)
  for (int v = 0; v < n; ++v) {
    if (st.labels[static_cast<size_t>(v)] < 0)
      st.labels[static_cast<size_t>(v)] = labels[static_cast<size_t>(v)];
    ++count[labels[static_cast<size_t>(v)]].first;
    ++count[st.labels[static_cast<size_t>(v)]].second;
  }
  for (int v = 0; v < n; ++v) {
    const int before = labels[static_cast<size_t>(v)];
    const auto& c = count[before];
    if (before > 0 && c.second < options.min_kept * c.first) continue;
    const int after = st.labels[static_cast<size_t>(v)];
    const auto& ca = count[after];
    if (after > 0 && ca.second < options.min_kept * ca.first) continue;
    labels[static_cast<size_t>(v)] = after;
  }
}

}  // namespace orthoset
