// Triangulating planar polygons (with holes): the bottom of a flat base, the floor of a tooth's stub.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

namespace orthoset {

/// Constrained Delaunay triangulation (CGAL, exact predicates) of the region bounded by `loops`, closed
/// polygons in the plane, each an ordered list of points; a point inside an odd number of loops is
/// inside (so a loop inside another is a hole). Triangles index the loops' points in concatenated order
/// (loop 0's points first) and are counter-clockwise in the plane. nullopt when two points coincide or
/// two loop edges cross (the loops are not disjoint simple polygons). O(n log n).
std::optional<std::vector<std::array<int, 3>>> triangulate_planar_loops(
    const std::vector<std::vector<Eigen::Vector2d>>& loops);

}  // namespace orthoset
