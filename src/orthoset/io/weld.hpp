// Merging coincident vertices: STL stores three unshared corners per triangle, and scans exported
// per face come the same way. Used by the STL reader; usable on any corner soup.
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct WeldResult {
  std::vector<Vec3> positions;  ///< mm, the merged vertices in order of first appearance
  std::vector<int> remap;       ///< for each input point, its index into `positions`
};

/// Merges points closer than `tolerance` (mm). tolerance == 0 merges exactly equal positions only
/// (+0 and -0 are equal); tolerance > 0 merges greedily in input order: each point joins the first
/// kept vertex within `tolerance` (Euclidean), found through a hash grid of cell size 8 * `tolerance`, or
/// becomes a new vertex. Expected O(n) time and memory. Precondition: finite coordinates, tolerance >= 0.
WeldResult weld_points(const std::vector<Vec3>& points, double tolerance);

/// Welds a mesh's vertices in place (faces re-indexed, colours and normals of the kept vertex win).
/// Faces that collapse are kept: dropping them is repair's job.
void weld_vertices(Mesh& mesh, double tolerance);

}  // namespace orthoset
