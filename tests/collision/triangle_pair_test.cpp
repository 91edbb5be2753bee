#include "orthoset/collision/triangle_pair.hpp"

#include <gtest/gtest.h>

#include <random>

namespace orthoset {
namespace {

Triangle random_triangle(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  return {Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng))};
}

Vec3 barycentric_point(const Triangle& t, double s, double r) {
  if (s + r > 1.0) {
    s = 1.0 - s;
    r = 1.0 - r;
  }
  return t[0] + s * (t[1] - t[0]) + r * (t[2] - t[0]);
}

TEST(TrianglePair, DistanceIsNeverAboveDenseSamplingAndItsPointsLieOnTheTriangles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Triangle a = random_triangle(rng, 1.0);
    Triangle b = random_triangle(rng, 1.0);
    for (Vec3& v : b) v += Vec3(1.5, 0.3, 0.0);
    Vec3 pa, pb;
    const double d = triangle_distance(a, b, &pa, &pb);
    EXPECT_NEAR((pa - pb).norm(), d, 1e-12);
    EXPECT_NEAR((closest_point_on_triangle(pa, a) - pa).norm(), 0.0, 1e-9);
    EXPECT_NEAR((closest_point_on_triangle(pb, b) - pb).norm(), 0.0, 1e-9);
    // Dense sampling of point pairs can only find distances at or above the exact one.
    double sampled = 1e9;
    for (int k = 0; k < 400; ++k) {
      const Vec3 x = barycentric_point(a, u01(rng), u01(rng));
      sampled = std::min(sampled, (closest_point_on_triangle(x, b) - x).norm());
    }
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_LE(sampled - d, 0.25) << "sampling close to the exact distance";
  }
}

// With a limit: the same distance and points when it is below the limit, at least the limit otherwise
// (the distance query passes its best so far, skipping the sub-tests that cannot beat it).
TEST(TrianglePair, DistanceBelowALimitIsExactAndAtLeastTheLimitOtherwise) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> shift(0.0, 3.0), factor(0.5, 1.5);
  int below = 0, above = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Triangle a = random_triangle(rng, 1.0);
    Triangle b = random_triangle(rng, 1.0);
    const Vec3 offset(shift(rng), shift(rng), 0.0);
    for (Vec3& v : b) v += offset;
    Vec3 pa, pb;
    const double exact = triangle_distance(a, b, &pa, &pb);
    const double limit = exact * factor(rng);
    Vec3 qa, qb;
    const double d = triangle_distance(a, b, &qa, &qb, limit);
    if (exact < limit) {
      ++below;
      EXPECT_EQ(d, exact);
      EXPECT_EQ(qa, pa);
      EXPECT_EQ(qb, pb);
    } else {
      ++above;
      EXPECT_GE(d, limit);
    }
  }
  EXPECT_GT(below, 500);
  EXPECT_GT(above, 500);
}

TEST(TrianglePair, CrossingTrianglesIntersectAndHaveDistanceZero) {
  const Triangle a = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
  const Triangle b = {Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), Vec3(3, 3, 0.2)};
  Vec3 x;
  EXPECT_TRUE(triangles_intersect(a, b, &x));
  EXPECT_NEAR(x.z(), 0.0, 1e-12);
  Vec3 pa, pb;
  EXPECT_EQ(triangle_distance(a, b, &pa, &pb), 0.0);
}

// The plane bound from stored unit normals (as the distance search's leaves use it) is the one from
// the triangles themselves, and below their distance; where it is > 0 the triangles are apart and
// separated_triangle_distance is triangle_distance.
TEST(TrianglePair, PlaneBoundFromUnitNormalsMatchesAndSeparatedDistanceAgrees) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> shift(0.0, 2.0);
  const auto unit_normal = [](const Triangle& t) {
    return Vec3((t[1] - t[0]).cross(t[2] - t[0]).normalized());
  };
  int apart = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Triangle a = random_triangle(rng, 1.0);
    Triangle b = random_triangle(rng, 1.0);
    const Vec3 offset(shift(rng), 0.0, shift(rng));
    for (Vec3& v : b) v += offset;
    Vec3 n, pa, pb, qa, qb;
    const double plane = triangle_plane_bound(a, unit_normal(a), b, unit_normal(b));
    EXPECT_NEAR(plane, triangle_plane_bound(a, b, &n), 1e-12);
    const double d = triangle_distance(a, b, &pa, &pb);
    EXPECT_LE(plane, d + 1e-12);
    if (!(plane > 0.0)) continue;
    ++apart;
    EXPECT_EQ(separated_triangle_distance(a, b, &qa, &qb), d);
    EXPECT_EQ(qa, pa);
    EXPECT_EQ(qb, pb);
  }
  EXPECT_GT(apart, 500);
}

// Touching only where a vertex lies on the other's plane (here b's edge lies in a's plane and meets
// a's edge at one point): still an intersection, in both orders; moved 1e-3 mm off, none. (Without a
// vertex on the other plane, triangles_intersect skips its edge-edge tests.)
TEST(TrianglePair, TouchingWithAnEdgeInTheOtherPlaneIntersects) {
  const Triangle a = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)};
  const Triangle b = {Vec3(1, 1, 0), Vec3(2, 2, 0), Vec3(1.5, 1.5, 1)};
  EXPECT_TRUE(triangles_intersect(a, b));
  EXPECT_TRUE(triangles_intersect(b, a));
  const Vec3 off(1e-3, 1e-3, 0);
  const Triangle apart = {b[0] + off, b[1] + off, b[2] + off};
  EXPECT_FALSE(triangles_intersect(a, apart));
  EXPECT_FALSE(triangles_intersect(apart, a));
  Vec3 pa, pb;
  EXPECT_NEAR(triangle_distance(a, apart, &pa, &pb), off.norm(), 1e-12);
}

TEST(TrianglePair, CoplanarOverlapAndContainmentIntersect) {
  const Triangle a = {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0)};
  const Triangle inside = {Vec3(0.5, 0.5, 0), Vec3(1, 0.5, 0), Vec3(0.5, 1, 0)};
  const Triangle apart = {Vec3(5, 5, 0), Vec3(6, 5, 0), Vec3(5, 6, 0)};
  EXPECT_TRUE(triangles_intersect(a, inside));
  EXPECT_TRUE(triangles_intersect(inside, a));
  EXPECT_FALSE(triangles_intersect(a, apart));
  Vec3 pa, pb;
  EXPECT_NEAR(triangle_distance(a, apart, &pa, &pb), (Vec3(5, 5, 0) - Vec3(2, 2, 0)).norm(), 1e-12);
}

TEST(TrianglePair, ParallelSeparatedTrianglesHaveTheirPlaneDistance) {
  const Triangle a = {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0)};
  const Triangle b = {Vec3(1, 1, 0.3), Vec3(2, 1, 0.3), Vec3(1, 2, 0.3)};
  Vec3 pa, pb;
  EXPECT_NEAR(triangle_distance(a, b, &pa, &pb), 0.3, 1e-12);
  EXPECT_FALSE(triangles_intersect(a, b));
}

TEST(TrianglePair, ClosestPointFeatureClassification) {
  const Triangle t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  TriangleFeature f;
  closest_point_on_triangle(Vec3(-1, -1, 0.5), t, &f);
  EXPECT_EQ(f, TriangleFeature::kVertex0);
  closest_point_on_triangle(Vec3(0.5, -1, 0), t, &f);
  EXPECT_EQ(f, TriangleFeature::kEdge0);
  closest_point_on_triangle(Vec3(1, 1, 0), t, &f);
  EXPECT_EQ(f, TriangleFeature::kEdge1);
  closest_point_on_triangle(Vec3(-1, 0.5, 0), t, &f);
  EXPECT_EQ(f, TriangleFeature::kEdge2);
  const Vec3 q = closest_point_on_triangle(Vec3(0.2, 0.2, 3), t, &f);
  EXPECT_EQ(f, TriangleFeature::kFace);
  EXPECT_NEAR((q - Vec3(0.2, 0.2, 0)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace orthoset
