// Thinning of the feature band to a one-ring-wide boundary, keeping its topology.
//
// A morphological skeleton on the mesh's vertex graph (after Rössl, Kobbelt & Seidel 2000): border vertices
// of the region are removed one at a time, the least concave first (highest k_min), as long as removing
// one is "simple": its one-ring link contains exactly one run of region vertices and exactly one run of
// non-region vertices, so neither the region nor its complement splits, merges or gains a hole. What
// remains is a vertex set with no removable vertex: closed loops of one-ring width around every area the
// band enclosed (each tooth), sitting on the groove's most concave line. Dangling branches (fissures,
// specks that end nowhere) lose their end vertex after end vertex and vanish: they enclose nothing.
// Cost O(V log V).
#pragma once

#include <span>
#include <vector>

#include "orthoset/mesh/topology.hpp"

namespace orthoset {

/// Thins `region` (one flag per vertex) in place. `priority` (one value per vertex, e.g. k_min): vertices
/// with a higher value are removed first. With `movable`, only vertices flagged there may be removed (local
/// re-thinning after a paint stroke). Returns the number of vertices removed.
int thin_region(const MeshTopology& topo, std::span<const double> priority, std::vector<char>& region,
                const std::vector<char>* movable = nullptr);

/// True when removing v from region keeps the topology of region and complement (see above).
bool is_simple_vertex(const MeshTopology& topo, const std::vector<char>& region, int v);

}  // namespace orthoset
