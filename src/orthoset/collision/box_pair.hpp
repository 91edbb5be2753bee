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
// Edge axis L = e_i × r.col(j) (A's box axis i crossed with B's box axis j, in A's box frame):
// *len2 = |L|², *p = t·L and the return value |t·L| − (A's and B's box radii along L), all unnormalised.
inline double edge_axis(const Eigen::Matrix3d& r, const Eigen::Matrix3d& ar, const Vec3& t, const Vec3& ha,
                        const Vec3& hb, int i, int j, double* len2, double* p) {
  const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
  const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
  *len2 = r(i1, j) * r(i1, j) + r(i2, j) * r(i2, j);
  *p = t[i2] * r(i1, j) - t[i1] * r(i2, j);
  const double ra = ha[i1] * ar(i2, j) + ha[i2] * ar(i1, j);
  const double rb = hb[j1] * ar(i, j2) + hb[j2] * ar(i, j1);
  return std::abs(*p) - ra - rb;
}

// The 15-axis test. r: B's box axes in A's box frame (A^T R B), t: B's box centre in A's box frame;
// the result starts at `floor` (a bound already known, e.g. the sphere's) and returns as soon as one
// axis reaches `enough`.
inline double separation_in_frame(const Eigen::Matrix3d& r, const Vec3& t, const Vec3& ha, const Vec3& hb,
                                  double enough, double floor) {
  constexpr double kEps = 1e-9;
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += kEps;
  double best = floor;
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
    for (int j = 0; j < 3; ++j) {
      double len2, p;
      const double num = edge_axis(r, ar, t, ha, hb, i, j, &len2, &p);
      if (len2 < 1e-12) continue;
      const double s = num / std::sqrt(len2);
      if (s >= enough) return s;
      best = std::max(best, s);
    }
  }
  return best;
}
}  // namespace box

/// Largest separation of the two oriented boxes along the 15 separating-axis candidates, each
/// normalised: a lower bound on their Euclidean distance (mm), ≤ 0 when they overlap. Returns as soon
/// as one axis separates them by at least `enough`.
inline double box_separation(const BvhNode& a, const BvhNode& b, const Pose& rel, double enough) {
  const Eigen::Matrix3d r = a.axes.transpose() * (rel.rotation * b.axes);
  const Vec3 t = a.axes.transpose() * (rel.apply(b.center) - a.center);
  return box::separation_in_frame(r, t, a.half, b.half, enough, -std::numeric_limits<double>::infinity());
}

/// The separations of two nodes the time of contact uses, with their directions (unit, body A's
/// frame, from A towards B).
struct NodeSeparations {
  double line = -std::numeric_limits<double>::infinity();  ///< mm: sphere bound and boxes' separation
                                                           ///< along the centre line (the larger)
  Vec3 line_dir = Vec3::UnitX();                           ///< the centre line
  double box = -std::numeric_limits<double>::infinity();   ///< mm: largest of the box axes tried, only
                                                           ///< when above `floor` (else -inf)
  Vec3 box_dir = Vec3::UnitX();                            ///< that axis
};

/// One pass (B's box mapped into A's box frame once): the sphere bound, the centre-line axis (the
/// candidate the 15 axes miss when the boxes lie diagonally from each other) and the box axes, of
/// which only a separation above `floor` (≥ 0) is kept. The 9 edge axes are tried only when neither
/// the 6 face axes nor the centre line separate the nodes by more than `floor` (measured on the time
/// of contact: 1.1-1.35x faster on all 9 benchmark cases, with 5-15% more events); an edge axis takes
/// its square root only when it beats the best so far (compared squared, sound because only values
/// above floor ≥ 0 matter).
inline NodeSeparations node_separations(const BvhNode& a, const BvhNode& b, const Pose& rel, double floor) {
  constexpr double kEps = 1e-9;
  NodeSeparations out;
  const Vec3 dc = rel.apply(b.center) - a.center;
  const double dn = dc.norm();
  const Eigen::Matrix3d r = a.axes.transpose() * (rel.rotation * b.axes);
  const Vec3 t = a.axes.transpose() * dc;
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += kEps;
  out.line = dn - a.radius - b.radius;
  if (dn > 0.0) {
    out.line_dir = dc / dn;
    const Vec3 la = t / dn;
    const Vec3 lb = r.transpose() * la;
    out.line = std::max(out.line, std::max(dn - a.half.dot(la.cwiseAbs()) - b.half.dot(lb.cwiseAbs()), 0.0));
  }
  const Vec3& ha = a.half;
  const Vec3& hb = b.half;
  double best = std::max(floor, 0.0);
  Vec3 axis = Vec3::Zero();  // in A's box frame; zero: nothing above floor
  for (int i = 0; i < 3; ++i) {
    const double s = std::abs(t[i]) - ha[i] - hb.dot(ar.row(i));
    if (s > best) {
      best = s;
      axis = Vec3::Unit(i) * (t[i] >= 0.0 ? 1.0 : -1.0);
    }
  }
  for (int j = 0; j < 3; ++j) {
    const double p = t.dot(r.col(j));
    const double s = std::abs(p) - ha.dot(ar.col(j)) - hb[j];
    if (s > best) {
      best = s;
      axis = r.col(j) * (p >= 0.0 ? 1.0 : -1.0);
    }
  }
  const bool edges = axis == Vec3::Zero() && !(out.line > floor);  // nothing separates yet
  for (int i = 0; i < (edges ? 3 : 0); ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      double len2, p;
      const double num = box::edge_axis(r, ar, t, ha, hb, i, j, &len2, &p);
      if (len2 < 1e-12) continue;
      // num / len > best ≥ 0 needs num > 0 and num² > best²·len²
      if (num <= 0.0 || num * num <= best * best * len2) continue;
      const double len = std::sqrt(len2);
      best = num / len;
      // L = e_i x r.col(j): components i1 = -r(i2, j), i2 = r(i1, j).
      axis = Vec3::Zero();
      axis[i1] = -r(i2, j);
      axis[i2] = r(i1, j);
      axis *= (p >= 0.0 ? 1.0 : -1.0) / len;
    }
  }
  if (axis != Vec3::Zero()) {
    out.box = best;
    out.box_dir = a.axes * axis;
  }
  return out;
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
  return box::separation_in_frame(r, t, a.half, b.half, enough, s);
}

/// Triangle `t` of body B mapped into body A's frame.
inline Triangle map_triangle(const Pose& rel, const Triangle& t) {
  return {rel.apply(t[0]), rel.apply(t[1]), rel.apply(t[2])};
}

}  // namespace orthoset::detail
