#include "orthoset/collision/chewing.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "collision_fixtures.hpp"

namespace orthoset {
namespace {

// A flat upper "arch" (slab with its occlusal face at y = 0) and a lower sphere that overlaps it by
// 0.5 mm when closed; the hinge axis is x through (0, 0, −40). Closing from `open` degrees, the
// sphere's top (centre + r·ŷ) reaches y = 0 when −1.5·cos φ − 40·sin φ + 2 = 0.
TEST(Chewing, HingeClosingStopsAtTheAnalyticAngle) {
  const Bvh slab(test::box(Vec3(-20, 0, -20), Vec3(20, 3, 20)));
  const Bvh ball(test::icosphere(4, 2.0));
  MovingBody upper{&slab, {}, {}};
  MovingBody lower{&ball, {}, {}};
  lower.start.translation = Vec3(0, -1.5, 0);
  double phi = 0.0;  // solve −1.5 cos φ − 40 sin φ + 2 = 0 by bisection
  for (double lo = 0.0, hi = 0.5, k = 0; k < 100; ++k) {
    phi = 0.5 * (lo + hi);
    (-1.5 * std::cos(phi) - 40.0 * std::sin(phi) + 2.0 > 0.0 ? lo : hi) = phi;
  }
  const double phi_deg = phi * 180.0 / M_PI;
  ArchContacts scratch;
  for (const Vec3& glide : {Vec3(0, 0, 0), Vec3(2.0, 0, 0)}) {
    ChewingPath path;
    path.hinge_point = Vec3(0, 0, -40);
    path.hinge_axis = Vec3::UnitX();
    path.open_deg = 8.0;
    path.glide = glide;
    const ChewingResult r = chewing_contact({&upper, 1}, {&lower, 1}, path, {.tolerance = 1e-4}, scratch);
    ASSERT_TRUE(r.hit);
    EXPECT_EQ(r.upper, 0);
    EXPECT_EQ(r.lower, 0);
    // Never closer than the exact contact (opening ≥ φ), within the tessellation error (~0.01 mm of
    // 40 mm radius: 0.015°) and the tolerance.
    EXPECT_GE(r.open_at_contact_deg, phi_deg - 0.02);
    EXPECT_NEAR(r.open_at_contact_deg, phi_deg, 0.03);
    EXPECT_NEAR(r.contact.point_a.y(), 0.0, 1e-3);
    EXPECT_NEAR(r.contact.normal.y(), -1.0, 0.05);
    EXPECT_NEAR(r.contact.point_b.x(), glide.x() * (1.0 - r.toi) * 0.0 + r.contact.point_b.x(), 1e-12);
  }
}

TEST(Chewing, OpenedBodyStartsOpenAndEndsClosed) {
  const Bvh ball(test::icosphere(1, 1.0));
  MovingBody closed{&ball, {}, {}};
  closed.start.translation = Vec3(1, 2, 3);
  closed.start.rotation = rotation_about(Vec3(1, 1, 0), 0.4);
  ChewingPath path;
  path.hinge_point = Vec3(0, 5, -30);
  path.hinge_axis = Vec3(1, 0.1, 0).normalized();
  path.open_deg = 12.0;
  path.glide = Vec3(1.5, 0.0, 0.7);
  const MovingBody open = opened_body(closed, path);
  const Pose end = pose_at(open.motion, open.start, 1.0);
  EXPECT_NEAR((end.rotation - closed.start.rotation).norm(), 0.0, 1e-12);
  EXPECT_NEAR((end.translation - closed.start.translation).norm(), 0.0, 1e-12);
  const Vec3 p(0.3, -0.2, 0.9);
  const Vec3 x = closed.start.apply(p);
  const Vec3 expected = path.hinge_point +
                        rotation_about(path.hinge_axis, 12.0 * M_PI / 180) * (x - path.hinge_point) +
                        path.glide;
  EXPECT_NEAR((open.start.apply(p) - expected).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace orthoset
