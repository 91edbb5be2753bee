// Lower bounds on the distance between two hierarchy nodes of two bodies (internal to collision/).
// The node of body B is mapped into body A's frame by `rel` (B body -> A body).
#pragma once

#include <algorithm>
#include <cmath>

#include "orthoset/collision/bvh.hpp"
#include "orthoset/collision/rigid_motion.hpp"

namespace orthoset::detail {

/// Sphere bound: |c_a − c_b| − r_a − r_b (mm; negative when the spheres overlap).
inline double sphere_separation(const BvhNode& a, const BvhNode& b, const Pose& rel) {
  return (rel.apply(b.center) - a.center).norm() - a.radius - b.radius;
}

/// Largest separation of the two oriented boxes along the 15 separating-axis candidates, each
/// normalised: a lower bound on their Euclidean distance (mm), ≤ 0 when they overlap. Returns as soon
/// as one axis separates them by at least `enough`.
inline double box_separation(const BvhNode& a, const BvhNode& b, const Pose& rel, double enough) {
  constexpr double kEps = 1e-9;
  const Eigen::Matrix3d r = a.axes.transpose() * (rel.rotation * b.axes);
  const Vec3 t = a.axes.transpose() * (rel.apply(b.center) - a.center);
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += kEps;
  const Vec3& ha = a.half;
  const Vec3& hb = b.half;
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double s = std::abs(t[i]) - ha[i] - hb.dot(ar.row(i));
    if (s >= enough) return s;
    best = std::max(best, s);
  }
  for (int j = 0; j < 3; ++j) {
    const double s = std::abs(t.dot(r.col(j))) - ha.dot(ar.col(j)) - hb[j];
    if (s >= enough) return s;
    best = std::max(best, s);
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double len2 = r(i1, j) * r(i1, j) + r(i2, j) * r(i2, j);
      if (len2 < 1e-12) continue;
      const double proj = std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j));
      const double ra = ha[i1] * ar(i2, j) + ha[i2] * ar(i1, j);
      const double rb = hb[j1] * ar(i, j2) + hb[j2] * ar(i, j1);
      const double s = (proj - ra - rb) / std::sqrt(len2);
      if (s >= enough) return s;
      best = std::max(best, s);
    }
  }
  return best;
}

/// Lower bound (mm, ≥ 0 when separated) combining both; stops early once it reaches `enough`.
inline double node_lower_bound(const BvhNode& a, const BvhNode& b, const Pose& rel, double enough) {
  const double s = sphere_separation(a, b, rel);
  if (s >= enough) return s;
  return std::max(s, box_separation(a, b, rel, enough));
}

/// Triangle `t` of body B mapped into body A's frame.
inline Triangle map_triangle(const Pose& rel, const Triangle& t) {
  return {rel.apply(t[0]), rel.apply(t[1]), rel.apply(t[2])};
}

}  // namespace orthoset::detail
