#include "orthoset/collision/penetration.hpp"

#include <gtest/gtest.h>

#include "collision_fixtures.hpp"

namespace orthoset {
namespace {

TEST(Penetration, OverlappingSpheresHaveTheirAnalyticDepthAndDirection) {
  const Mesh s1 = test::icosphere(4, 3.0), s2 = test::icosphere(4, 2.0);
  const Bvh a(s1), b(s2);
  ASSERT_TRUE(a.closed() && b.closed());
  const Vec3 dir = Vec3(1, 2, -0.5).normalized();
  for (double centre : {4.9, 4.5, 4.0, 3.0}) {
    Pose pb;
    pb.translation = centre * dir;
    pb.rotation = rotation_about(Vec3(0.3, 1, 0), 0.7);
    const PenetrationResult r = penetration(a, Pose{}, b, pb);
    ASSERT_TRUE(r.valid && r.penetrating);
    EXPECT_NEAR(r.depth, 5.0 - centre, 0.03) << centre;  // tessellation within ~0.01 mm
    EXPECT_GT(r.direction.dot(dir), 0.98) << centre;     // B must move away along the centre line
    // Moving B by depth along direction (plus a hair) takes its deepest vertex out of A.
    Pose moved = pb;
    moved.translation += (r.depth + 1e-6) * r.direction;
    EXPECT_GE(signed_distance(a, r.point_b + (r.depth + 1e-6) * r.direction), -1e-9);
  }
}

TEST(Penetration, SeparatedOrOpenGiveNoDepth) {
  const Bvh a(test::icosphere(3, 1.0)), b(test::icosphere(3, 1.0));
  Pose pb;
  pb.translation = Vec3(2.5, 0, 0);
  const PenetrationResult r = penetration(a, Pose{}, b, pb);
  EXPECT_TRUE(r.valid);
  EXPECT_FALSE(r.penetrating);
  EXPECT_EQ(r.depth, 0.0);
  Mesh open = test::icosphere(3, 1.0);
  open.faces.pop_back();
  pb.translation = Vec3(1.0, 0, 0);
  EXPECT_FALSE(penetration(a, Pose{}, Bvh(open), pb).valid);
}

TEST(Penetration, ContainedBoxIsAsDeepAsItsDeepestCorner) {
  const Bvh big(test::box(Vec3(-5, -5, -5), Vec3(5, 5, 5)));
  const Bvh small(test::box(Vec3(-1, -1, -1), Vec3(1, 1, 1)));
  Pose pb;
  pb.translation = Vec3(3.5, 0, 0);
  const PenetrationResult r = penetration(big, Pose{}, small, pb);
  ASSERT_TRUE(r.penetrating);
  // Its corners (2.5, ±1, ±1) are 2.5 mm from the face x = 5, the deepest; pushing the small box out
  // along +x by 2.5 mm separates the solids: here pointwise and translational depth agree.
  EXPECT_NEAR(r.depth, 2.5, 1e-9);
  EXPECT_NEAR(r.direction.x(), 1.0, 1e-9);
}

}  // namespace
}  // namespace orthoset
