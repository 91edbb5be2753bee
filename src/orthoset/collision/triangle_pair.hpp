// Exact closest points and intersection tests between triangles, segments and points (double).
// The building blocks of every collision query; no allocation, no exceptions.
#pragma once

#include <algorithm>
#include <array>
#include <limits>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

using Triangle = std::array<Vec3, 3>;

/// Which feature of a triangle a closest point lies on: vertex k, edge k (from vertex k to k+1 mod 3),
/// or the interior of the face.
enum class TriangleFeature : unsigned char { kVertex0, kVertex1, kVertex2, kEdge0, kEdge1, kEdge2, kFace };

/// Closest point of triangle t to p, and the feature it lies on.
Vec3 closest_point_on_triangle(const Vec3& p, const Triangle& t, TriangleFeature* feature = nullptr);

/// Squared distance between segments [p1, q1] and [p2, q2]; *c1, *c2 the closest points.
double segment_segment_sq(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3* c1, Vec3* c2);

/// True when the closed triangles share a point (crossing or coplanar overlap). Touching within
/// floating-point rounding may go either way. *point receives a common point when it returns true.
bool triangles_intersect(const Triangle& a, const Triangle& b, Vec3* point = nullptr);

/// Cheap lower bound on the distance between two triangles: when b lies strictly on one side of a's
/// plane, every point of b is at least the smallest distance of its vertices from that plane away from
/// a (and symmetrically); the larger of the two, 0 when neither applies. *normal receives the unit
/// plane normal that gave it, oriented from a towards b (untouched when the bound is 0).
double triangle_plane_bound(const Triangle& a, const Triangle& b, Vec3* normal);

/// triangle_plane_bound from the triangles' unit normals (each (v1 − v0) × (v2 − v0) normalised, zero
/// for a degenerate triangle: then that side gives 0): no cross product, square root or division.
/// The bound only (mm).
inline double triangle_plane_bound(const Triangle& a, const Vec3& normal_a, const Triangle& b,
                                   const Vec3& normal_b) {
  const auto side = [](const Triangle& x, const Vec3& n, const Triangle& y) {
    const double o = n.dot(x[0]);
    const double d0 = n.dot(y[0]) - o, d1 = n.dot(y[1]) - o, d2 = n.dot(y[2]) - o;
    if (d0 > 0.0 && d1 > 0.0 && d2 > 0.0) return std::min(d0, std::min(d1, d2));
    if (d0 < 0.0 && d1 < 0.0 && d2 < 0.0) return -std::max(d0, std::max(d1, d2));
    return 0.0;
  };
  return std::max(side(a, normal_a, b), side(b, normal_b, a));
}

/// Euclidean distance (mm) between two closed triangles, 0 when they intersect; *pa, *pb the closest
/// points (equal when they intersect). With a `limit` (mm): exact, with its points, when the distance
/// is below it; otherwise some value ≥ `limit` (*pa, *pb unspecified): the edge-edge and vertex-face
/// tests whose axis-aligned boxes are not closer than the limit (or than the best so far) are skipped.
double triangle_distance(const Triangle& a, const Triangle& b, Vec3* pa, Vec3* pb,
                         double limit = std::numeric_limits<double>::infinity());

/// triangle_distance of two triangles known not to intersect (e.g. triangle_plane_bound > 0: one lies
/// strictly on one side of the other's plane): the same without the intersection test.
double separated_triangle_distance(const Triangle& a, const Triangle& b, Vec3* pa, Vec3* pb,
                                   double limit = std::numeric_limits<double>::infinity());

}  // namespace orthoset
