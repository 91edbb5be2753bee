// Lower bounds on the distance between two hierarchy nodes of two bodies (internal to collision/).
// The node of body B is mapped into body A's frame by `rel` (B body -> A body).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "orthoset/collision/bvh.hpp"
#include "orthoset/collision/rigid_motion.hpp"

namespace orthoset::detail {

/// Sphere bound: |c_a − c_b| − r_a − r_b (mm; negative when the spheres overlap).
inline double sphere_separation(const BvhNode& a, const BvhNode& b, const Pose& rel) {
  return (rel.apply(b.center) - a.center).norm() - a.radius - b.radius;
}

namespace box {
// The 15-axis test, with (kAxis) or without the axis of the largest separation; one body so that the
// two forms cannot drift apart, compiled separately so that the plain form keeps its early exits and
// carries no axis bookkeeping (measured: one run-time form with the axis bookkeeping made distance 1.2-1.6x
// slower).
// r: B's box axes in A's box frame (A^T R B), t: B's box centre in A's box frame; `best` starts at
// `floor` (a bound already known, e.g. the sphere's).
template <bool kAxis>
inline double separation_in_frame(const Eigen::Matrix3d& r, const Vec3& t, const Vec3& ha, const Vec3& hb,
                                  const Eigen::Matrix3d& a_axes, double enough, double floor, Vec3* axis) {
  constexpr double kEps = 1e-9;
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += kEps;
  double best = floor;
  [[maybe_unused]] Vec3 best_axis = Vec3::UnitX();  // in A's node frame
  auto take = [&](double s, auto&& axis_of) {
    if constexpr (kAxis) {
      if (s > best) {
        best = s;
        best_axis = axis_of();
      }
      return false;
    } else {
      if (s >= enough) {
        best = s;
        return true;
      }
      best = std::max(best, s);
      return false;
    }
  };
  for (int i = 0; i < 3; ++i) {
    const double s = std::abs(t[i]) - ha[i] - hb.dot(ar.row(i));
    if (take(s, [&] { return Vec3(Vec3::Unit(i) * (t[i] >= 0.0 ? 1.0 : -1.0)); })) return best;
  }
  for (int j = 0; j < 3; ++j) {
    const double p = t.dot(r.col(j));
    const double s = std::abs(p) - ha.dot(ar.col(j)) - hb[j];
    if (take(s, [&] { return Vec3(r.col(j) * (p >= 0.0 ? 1.0 : -1.0)); })) return best;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double len2 = r(i1, j) * r(i1, j) + r(i2, j) * r(i2, j);
      if (len2 < 1e-12) continue;
      const double p = t[i2] * r(i1, j) - t[i1] * r(i2, j);
      const double ra = ha[i1] * ar(i2, j) + ha[i2] * ar(i1, j);
      const double rb = hb[j1] * ar(i, j2) + hb[j2] * ar(i, j1);
      const double len = std::sqrt(len2);
      const double s = (std::abs(p) - ra - rb) / len;
      // L = e_i x r.col(j): components i1 = -r(i2, j), i2 = r(i1, j).
      if (take(s, [&] {
            Vec3 l = Vec3::Zero();
            l[i1] = -r(i2, j);
            l[i2] = r(i1, j);
            return Vec3(l * ((p >= 0.0 ? 1.0 : -1.0) / len));
          }))
        return best;
    }
  }
  if constexpr (kAxis) *axis = a_axes * best_axis;
  return best;
}

template <bool kAxis>
inline double separation(const BvhNode& a, const BvhNode& b, const Pose& rel, double enough, Vec3* axis) {
  const Eigen::Matrix3d r = a.axes.transpose() * (rel.rotation * b.axes);
  const Vec3 t = a.axes.transpose() * (rel.apply(b.center) - a.center);
  return separation_in_frame<kAxis>(r, t, a.half, b.half, a.axes, enough,
                                    -std::numeric_limits<double>::infinity(), axis);
}
}  // namespace box

/// Largest separation of the two oriented boxes along the 15 separating-axis candidates, each
/// normalised: a lower bound on their Euclidean distance (mm), ≤ 0 when they overlap. Returns as soon
/// as one axis separates them by at least `enough`.
inline double box_separation(const BvhNode& a, const BvhNode& b, const Pose& rel, double enough) {
  return box::separation<false>(a, b, rel, enough, nullptr);
}

/// As box_separation, without early exit, also giving the separating axis of the largest separation:
/// a unit vector in body A's frame pointing from A's box towards B's box.
inline double box_separation_axis(const BvhNode& a, const BvhNode& b, const Pose& rel, Vec3* axis) {
  return box::separation<true>(a, b, rel, 0.0, axis);
}

/// Separation of the two boxes along their centre line L (unit, body A's frame, from A to B), the
/// candidate axis the 15 of box_separation miss when the boxes lie diagonally from each other (it
/// halves the node pairs a distance query visits on tooth pairs). Also gives the sphere separation
/// along the same line. Returns -inf for coincident centres.
inline double centre_line_separation(const BvhNode& a, const BvhNode& b, const Pose& rel, Vec3* line,
                                     double* sphere) {
  const Vec3 dc = rel.apply(b.center) - a.center;
  const double dn = dc.norm();
  *sphere = dn - a.radius - b.radius;
  if (!(dn > 0.0)) {
    *line = Vec3::UnitX();
    return -std::numeric_limits<double>::infinity();
  }
  *line = dc / dn;
  const Vec3 la = a.axes.transpose() * *line;
  const Vec3 lb = b.axes.transpose() * (rel.rotation.transpose() * *line);
  return dn - a.half.dot(la.cwiseAbs()) - b.half.dot(lb.cwiseAbs());
}

/// Lower bound (mm, ≥ 0 when separated): the sphere bound, the centre-line axis and the 15 axes of
/// box_separation; stops early once it reaches `enough`.
/// One pass: the sphere bound first (one mapped centre), then B's box in A's box frame (A^T R B and
/// the centre, computed once), from which the centre-line axis costs one more 3x3 product (its
/// directions in both box frames are t / |t| and r^T t / |t|), then the 15 axes.
inline double node_lower_bound(const BvhNode& a, const BvhNode& b, const Pose& rel, double enough) {
  const Vec3 dc = rel.apply(b.center) - a.center;
  const double dn = dc.norm();
  const double sphere = dn - a.radius - b.radius;
  if (sphere >= enough) return sphere;
  const Eigen::Matrix3d r = a.axes.transpose() * (rel.rotation * b.axes);
  const Vec3 t = a.axes.transpose() * dc;
  double s = sphere;
  if (dn > 0.0) {
    const Vec3 la = t / dn;
    const Vec3 lb = r.transpose() * la;
    s = std::max(s, dn - a.half.dot(la.cwiseAbs()) - b.half.dot(lb.cwiseAbs()));
    if (s >= enough) return s;
  }
  return box::separation_in_frame<false>(r, t, a.half, b.half, a.axes, enough, s, nullptr);
}

/// Triangle `t` of body B mapped into body A's frame.
inline Triangle map_triangle(const Pose& rel, const Triangle& t) {
  return {rel.apply(t[0]), rel.apply(t[1]), rel.apply(t[2])};
}

}  // namespace orthoset::detail
