#include "orthoset/collision/distance.hpp"

#include <gtest/gtest.h>

#include "collision_fixtures.hpp"

namespace orthoset {
namespace {

// Compares distance() with FCL's on `n` random poses of B around pose_b; returns how many poses
// were separated.
int compare_with_fcl(const test::MeshPair& c, int n, double deg, double shift, unsigned seed) {
  const Bvh a(c.a), b(c.b);
  const Bvh b_aabb(c.b, {BoundingVolume::kAabb, 2});
  const auto fa = test::fcl_model(c.a), fb = test::fcl_model(c.b);
  const Vec3 center_b = test::mesh_center(c.b);
  std::mt19937 rng(seed);
  DistanceCache cache;
  int separated = 0;
  for (int k = 0; k < n; ++k) {
    const Pose pb = test::perturbed(rng, c.pose_b, center_b, deg, shift);
    const DistanceResult r = distance(a, Pose{}, b, pb);
    const bool fcl_hit = test::fcl_collide(*fa, Pose{}, *fb, pb);
    if (fcl_hit) {
      EXPECT_LE(r.distance, 1e-9) << c.name << " pose " << k << ": FCL finds an intersection";
      continue;
    }
    ++separated;
    const double ref = test::fcl_distance(*fa, Pose{}, *fb, pb);
    EXPECT_NEAR(r.distance, ref, 1e-7 + 1e-9 * ref) << c.name << " pose " << k;
    EXPECT_NEAR((r.point_a - r.point_b).norm(), r.distance, 1e-9);
    // The closest points lie on the surfaces.
    EXPECT_LE(signed_distance(a, r.point_a) * 0.0 + std::abs(signed_distance(a, r.point_a)), 1e-9);
    EXPECT_LE(std::abs(signed_distance(b, pb.inverse().apply(r.point_b))), 1e-9);
    // Another volume and the coherence cache give the same distance.
    EXPECT_NEAR(distance(a, Pose{}, b_aabb, pb).distance, r.distance, 1e-12);
    EXPECT_NEAR(distance(a, Pose{}, b, pb, {.tolerance = 0.0, .cache = &cache}).distance, r.distance, 1e-12);
    // With a tolerance the result is within it.
    const double approx = distance(a, Pose{}, b, pb, {.tolerance = 0.01}).distance;
    EXPECT_GE(approx, r.distance - 1e-12);
    EXPECT_LE(approx, r.distance + 0.01 + 1e-12);
  }
  return separated;
}

TEST(Distance, MatchesFclOnSyntheticTeeth) {
  test::MeshPair c{
      "synthetic", test::synthetic_tooth(3, Vec3(4, 5, 6)), test::synthetic_tooth(3, Vec3(5, 4, 6), 0.2), {}};
  c.pose_b.translation = Vec3(9.2, 0.0, 0.0);
  const int separated = compare_with_fcl(c, 600, 25.0, 1.5, 11);
  EXPECT_GT(separated, 100);
  EXPECT_LT(separated, 600);
}

TEST(Distance, MatchesFclOnRealToothPairs) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto upper = test::scan_teeth("iosseg-007-upper");
  ASSERT_TRUE(upper.count(16) && upper.count(17) && upper.count(11) && upper.count(21));
  for (const auto& [x, y] : {std::pair{16, 17}, std::pair{11, 21}, std::pair{14, 15}}) {
    test::MeshPair c{std::to_string(x) + "-" + std::to_string(y), upper.at(x), upper.at(y), {}};
    const int separated = compare_with_fcl(c, 500, 6.0, 0.8, static_cast<unsigned>(x));
    EXPECT_GT(separated, 50) << c.name;
  }
}

TEST(Distance, FarApartAndTouchingBoxes) {
  const Bvh a(test::box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  const Bvh b(test::box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  Pose pb;
  pb.translation = Vec3(3.5, 0.25, 0);
  const DistanceResult r = distance(a, Pose{}, b, pb);
  EXPECT_NEAR(r.distance, 2.5, 1e-12);
  EXPECT_NEAR(r.point_a.x(), 1.0, 1e-12);
  EXPECT_NEAR(r.point_b.x(), 3.5, 1e-12);
  pb.translation = Vec3(1.0, 0.5, 0.5);
  EXPECT_EQ(distance(a, Pose{}, b, pb).distance, 0.0);
}

// A flat n x n grid of squares (two triangles each) over [0, size]^2 at z = 0.
Mesh flat_grid(int n, double size) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(size * i / n, size * j / n, 0.0);
  auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.faces.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

// Two parallel grids 1 mm apart: every overlapping node pair has a bound just below the distance, so
// the best-first search fills its heap (1024 pairs) and goes on depth first; the answer stays exact.
TEST(Distance, ParallelGridsOverflowTheHeap) {
  const Bvh a(flat_grid(60, 10.0)), b(flat_grid(60, 10.0));
  Pose pb;
  pb.translation = Vec3(0.05, 0.03, 1.0);
  const DistanceResult r = distance(a, Pose{}, b, pb);
  EXPECT_NEAR(r.distance, 1.0, 1e-12);
  EXPECT_NEAR(r.point_b.z() - r.point_a.z(), 1.0, 1e-12);
  EXPECT_GT(r.node_tests, 4 * 1024);  // many more pairs than the heap holds were bounded
  // A tolerance stops the search early, within it.
  const DistanceResult approx = distance(a, Pose{}, b, pb, {.tolerance = 0.01});
  EXPECT_GE(approx.distance, 1.0 - 1e-12);
  EXPECT_LE(approx.distance, 1.01);
  EXPECT_LT(approx.node_tests, r.node_tests / 10);
}

}  // namespace
}  // namespace orthoset
