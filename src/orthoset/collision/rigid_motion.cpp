#include "orthoset/collision/rigid_motion.hpp"

#include <cmath>
#include <numbers>

namespace orthoset {

namespace {
Vec3 unit_or_z(const Vec3& axis) {
  const double n = axis.norm();
  return n > 0.0 ? Vec3(axis / n) : Vec3(Vec3::UnitZ());
}
}  // namespace

Eigen::Matrix3d rotation_about(const Vec3& axis, double angle_rad) {
  const double n = axis.norm();
  if (!(n > 0.0) || angle_rad == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle_rad, axis / n).toRotationMatrix();
}

Pose pose_at(const RigidMotion& motion, const Pose& start, double t) {
  const double angle = t * motion.angle_deg * std::numbers::pi / 180.0;
  const Eigen::Matrix3d r = rotation_about(motion.axis, angle);
  Pose out;
  out.rotation = r * start.rotation;
  out.translation = motion.pivot + r * (start.translation - motion.pivot) + t * motion.translation;
  return out;
}

MotionBound motion_bound(const RigidMotion& motion, const Pose& start) {
  MotionBound b;
  b.translation = motion.translation;
  b.translation_norm = motion.translation.norm();
  b.axis_world = unit_or_z(motion.axis);
  b.omega = std::abs(motion.angle_deg) * std::numbers::pi / 180.0;
  if (motion.axis.norm() == 0.0) b.omega = 0.0;
  const Pose inv = start.inverse();
  b.axis_body = inv.rotation * b.axis_world;
  b.pivot_body = inv.apply(motion.pivot);
  b.spin_body = motion.angle_deg < 0.0 ? Vec3(-b.axis_body) : b.axis_body;
  return b;
}

}  // namespace orthoset
