#include "orthoset/segmentation/boundary_smoothing.hpp"

#include <algorithm>
#include <map>

namespace orthoset {
namespace {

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
    int best = lab, top = 0;
    for (const auto& [l, c] : around)
      if (c > top) top = c, best = l;
    if (best != lab) {
      for (int v : comp) labels[static_cast<size_t>(v)] = best;
      changed = true;
    }
  }
  return changed;
}

}  // namespace

void clean_labels(const MeshTopology& topo, std::span<const Seed> seeds, std::vector<int>& labels,
                  const SmoothingOptions& options) {
  for (int& l : labels)
    if (l < 0) l = 0;
  for (int round = 0; round < 4 && reassign_islands(topo, seeds, labels); ++round) {
  }
  const int n = topo.num_vertices();
  std::vector<char> is_seed(static_cast<size_t>(n), 0);
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) is_seed[static_cast<size_t>(s.vertex)] = 1;
  std::vector<int> next = labels;
  for (int it = 0; it < options.iterations; ++it) {
    bool changed = false;
    for (int v = 0; v < n; ++v) {
      next[static_cast<size_t>(v)] = labels[static_cast<size_t>(v)];
      if (is_seed[static_cast<size_t>(v)]) continue;
      const auto nb = topo.vertex_neighbors(v);
      bool mixed = false;
      for (int w : nb) mixed = mixed || labels[static_cast<size_t>(w)] != labels[static_cast<size_t>(v)];
      if (!mixed) continue;
      int best = labels[static_cast<size_t>(v)], top = 0;
      for (int w : nb) {
        const int l = labels[static_cast<size_t>(w)];
        if (l == labels[static_cast<size_t>(v)]) continue;
        int c = 0;
        for (int u : nb) c += labels[static_cast<size_t>(u)] == l;
        if (c > top) top = c, best = l;
      }
      next[static_cast<size_t>(v)] =
          2 * top > static_cast<int>(nb.size()) ? best : labels[static_cast<size_t>(v)];
      changed = changed || next[static_cast<size_t>(v)] != labels[static_cast<size_t>(v)];
    }
    labels.swap(next);
    if (!changed) break;
  }
  for (int round = 0; round < 2 && reassign_islands(topo, seeds, labels); ++round) {
  }
}

}  // namespace orthoset
