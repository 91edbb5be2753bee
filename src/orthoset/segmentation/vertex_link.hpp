// The link of a vertex (its one-ring of neighbours) split into runs by a per-vertex flag: the local test
// behind the thinning's simple vertices (thinning.hpp) and the feature region's one-vertex gaps
// (feature_region.hpp).
#pragma once

#include <array>
#include <vector>

#include "orthoset/mesh/topology.hpp"

namespace orthoset {

/// The most neighbours a vertex may have for vertex_link_runs.
constexpr int kMaxLinkSize = 64;

/// Groups v's neighbours (in topo.vertex_neighbors(v) order) into runs: two neighbours joined by the edge
/// opposite v in one of v's faces are in one run when their `flags` are equal. run[i] is the run of
/// neighbour i, named by one of its members' indices (run[i] == i for exactly one member of each run).
/// Returns k, the number of neighbours, or 0 (run unset) when v has none or more than kMaxLinkSize.
/// Cost O(faces of v x k).
int vertex_link_runs(const MeshTopology& topo, const std::vector<char>& flags, int v,
                     std::array<int, kMaxLinkSize>& run);

}  // namespace orthoset
