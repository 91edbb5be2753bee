#include "orthoset/segmentation/arch_frame.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace orthoset {
namespace {

// Crown centroids of a symmetric arch y = 20 - 0.018 x² - 2e-6 x⁴ (mm) about the line x = axis_x, every
// 8 mm of x, in a frame whose anterior is turned `tilt_deg` away from the arch's own; `drop` points of
// the +x side left out (missing teeth).
struct ArchPoints {
  ArchFrame frame;
  std::vector<Vec3> points;
  std::vector<double> weights;
  Vec3 axis_point;  ///< where the mirror axis meets the arch
};

ArchPoints symmetric_arch(double axis_x, double tilt_deg, int drop) {
  ArchPoints a;
  const double t = tilt_deg * M_PI / 180.0, ct = std::cos(t), st = std::sin(t);
  auto place = [&](double u) {  // u: lateral distance from the axis
    const double v = 20 - 0.018 * u * u - 2e-6 * u * u * u * u;
    return Vec3(ct * u - st * v + axis_x, st * u + ct * v, 0.0);
  };
  for (double u = -24; u <= 24.01; u += 4.0) {
    if (u > 24.01 - 4.0 * drop) continue;
    a.points.push_back(place(u));
    a.weights.push_back(1.0);
  }
  a.axis_point = place(0);
  a.frame.curvature = 0.018;  // frame: the default axes, origin at 0
  return a;
}

TEST(ArchFrame, MirrorAxisOfAShiftedTiltedArchWithMissingTeeth) {
  for (double axis_x : {-6.0, 0.0, 5.0})
    for (double tilt : {-8.0, 0.0, 6.0})
      for (int drop : {0, 1}) {  // two missing on one side with a tilt of 8 degrees: off by 1.4 mm
        const ArchPoints a = symmetric_arch(axis_x, tilt, drop);
        const CrownCurve c = fit_crown_curve(a.frame, a.points, a.weights);
        const double s = mirror_axis_position(c, a.points, a.weights);
        const double truth = c.locate(a.axis_point).first;
        EXPECT_NEAR(s, truth, 1.0) << axis_x << " " << tilt << " " << drop;
      }
}

TEST(ArchFrame, MirrorAxisFollowsARigidMotionOfTheScan) {
  const ArchPoints a = symmetric_arch(4.0, 5.0, 1);
  const CrownCurve c = fit_crown_curve(a.frame, a.points, a.weights);
  const double s0 = mirror_axis_position(c, a.points, a.weights);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.3, Vec3(0.2, 0.7, -0.4).normalized()).toRotationMatrix();
  const Vec3 shift(12, -3, 40);
  ArchPoints b = a;
  for (auto& p : b.points) p = Vec3(R * p) + shift;
  b.frame.origin = Vec3(R * a.frame.origin) + shift;
  b.frame.occlusal = R * a.frame.occlusal;
  b.frame.anterior = R * a.frame.anterior;
  b.frame.lateral = R * a.frame.lateral;
  const CrownCurve cb = fit_crown_curve(b.frame, b.points, b.weights);
  EXPECT_NEAR(mirror_axis_position(cb, b.points, b.weights), s0, 1e-6);
  EXPECT_DOUBLE_EQ(mirror_axis_position(c, {}, {}), 0.0);  // too few points: the apex
}

// A point deep inside the arch has two feet on the parabola; its arch position must be one of them (a
// full Newton step from between them ran off by kilometres on real scans, and the crown-level bins sized
// from that range cost seconds).
TEST(ArchFrame, ArchPositionOfPointsInsideTheArchStaysOnTheArch) {
  ArchFrame f;
  f.curvature = 0.02;
  for (double x = -30; x <= 30; x += 1.5)
    for (double y = -60; y <= 5; y += 2.5) {
      const double s = f.arch_position(Vec3(x, y, 0));
      EXPECT_LT(std::abs(s), 120.0) << x << " " << y;
      // The foot lies on the side of the point (or on the axis).
      if (std::abs(x) > 1) {
        EXPECT_GE(s * x, 0.0) << x << " " << y;
      }
    }
}

}  // namespace
}  // namespace orthoset
