// Rigid poses and the seed paper's interpolated rigid motion (Yau 2010, eq. 3-7).
//
// A body's points live in its own (body) frame; its pose maps them to the world: x = R·p + t.
// A motion moves a body from its start pose (t = 0) to t = 1: a world point x0 of the body is at
//   x(t) = c + Rot(u, t·angle)·(x0 − c) + t·translation
// with c the pivot, u the unit axis and Rot(u, θ) the rotation by θ about u. This is the paper's
// R(t) = cos(ωt)·A + sin(ωt)·B + C (A = R0 − u·uᵀ·R0, B = u*·R0, C = u·uᵀ·R0) and T(t) = T0 + t·v,
// with the rotation centred at the pivot instead of the body origin.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// Rigid transform body -> world: x = rotation · p + translation (mm).
struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();  ///< mm

  Vec3 apply(const Vec3& p) const { return rotation * p + translation; }
  Pose inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }
  /// (this ∘ other)(p) = this(other(p)).
  Pose operator*(const Pose& other) const {
    return {rotation * other.rotation, rotation * other.translation + translation};
  }
};

/// Motion over t ∈ [0, 1] (see the file comment).
struct RigidMotion {
  Vec3 translation = Vec3::Zero();  ///< mm, total over t ∈ [0, 1]
  Vec3 axis = Vec3::UnitZ();        ///< unit rotation axis (world); normalised by the functions here
  double angle_deg = 0.0;           ///< degrees, total over t ∈ [0, 1]
  Vec3 pivot = Vec3::Zero();        ///< mm, world point the rotation is centred at
};

/// Rotation by angle_rad about `axis` (normalised here; a zero axis gives the identity).
Eigen::Matrix3d rotation_about(const Vec3& axis, double angle_rad);

/// World pose at time t of a body whose pose at t = 0 is `start` and which follows `motion`.
Pose pose_at(const RigidMotion& motion, const Pose& start, double t);

/// Bounds on how fast the points of one body move under a motion (mm per unit of t), valid for every
/// t: a point whose start position (world, t = 0) is x0 moves at a speed of at most
///   |translation| + angle_rad · dist(x0, axis line through the pivot),
/// and along a fixed world unit direction n at most translation·n + angle_rad·ρ·|u × n| (ρ = that
/// distance), because the rotation keeps the distance to its axis. Precomputed in the body frame.
struct MotionBound {
  Vec3 translation = Vec3::Zero();  ///< mm, world
  double translation_norm = 0.0;    ///< mm
  Vec3 axis_world = Vec3::UnitZ();  ///< unit
  double omega = 0.0;               ///< |angle| in radians
  Vec3 axis_body = Vec3::UnitZ();   ///< the rotation axis in the body frame (unit)
  Vec3 pivot_body = Vec3::Zero();   ///< the pivot in the body frame (mm)
  Vec3 spin_body = Vec3::UnitZ();   ///< axis_body oriented so that the body turns positively about it

  /// Distance (mm) of a body-frame point from the rotation axis line.
  double rho(const Vec3& p_body) const { return (p_body - pivot_body).cross(axis_body).norm(); }
  /// Speed bound (mm per unit t) of any point within `radius` of body-frame point `p_body`.
  double speed(const Vec3& p_body, double radius) const {
    return translation_norm + omega * (rho(p_body) + radius);
  }
};

MotionBound motion_bound(const RigidMotion& motion, const Pose& start);

}  // namespace orthoset
