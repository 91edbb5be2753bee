#include "orthoset/collision/bvh.hpp"

#include <gtest/gtest.h>

#include "collision_fixtures.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

bool box_contains(const BvhNode& n, const Vec3& p, double eps = 1e-9) {
  const Vec3 q = n.axes.transpose() * (p - n.center);
  return (q.cwiseAbs().array() <= n.half.array() + eps).all() && (p - n.center).norm() <= n.radius + eps;
}

void expect_bounds_hold(const Bvh& bvh) {
  const auto nodes = bvh.nodes();
  const auto tris = bvh.triangles();
  std::vector<int> covered(tris.size(), 0);
  std::vector<std::pair<int, int>> stack = {{0, 0}};
  while (!stack.empty()) {
    const auto [i, parent] = stack.back();
    stack.pop_back();
    const BvhNode& n = nodes[static_cast<size_t>(i)];
    EXPECT_NEAR((n.axes.transpose() * n.axes - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
    EXPECT_GT(n.axes.determinant(), 0.0);
    if (n.leaf()) {
      for (int t = n.first; t < n.first + n.count; ++t) {
        ++covered[static_cast<size_t>(t)];
        for (const Vec3& v : tris[static_cast<size_t>(t)]) {
          EXPECT_TRUE(box_contains(n, v));
          EXPECT_TRUE(box_contains(nodes[static_cast<size_t>(parent)], v));
        }
      }
    } else {
      stack.push_back({n.first, i});
      stack.push_back({n.first + 1, i});
    }
  }
  for (int c : covered) EXPECT_EQ(c, 1);
}

TEST(Bvh, EveryTriangleLiesInItsLeafAndParentBoxesAndIsCoveredOnce) {
  const Mesh m = test::synthetic_tooth(3, Vec3(4, 5, 6));
  for (BoundingVolume v : {BoundingVolume::kObb, BoundingVolume::kAabb}) {
    const Bvh bvh(m, {v, 2});
    expect_bounds_hold(bvh);
    EXPECT_EQ(static_cast<int>(bvh.triangles().size()), m.num_faces());
    EXPECT_LE(bvh.depth(), 12);
  }
}

TEST(Bvh, ClosedMeshesGetPseudoNormalsOpenOnesDoNot) {
  EXPECT_TRUE(Bvh(test::icosphere(2)).closed());
  Mesh open = test::icosphere(2);
  open.faces.pop_back();
  EXPECT_FALSE(Bvh(open).closed());
}

TEST(Bvh, SignedDistanceMatchesASphere) {
  const Bvh bvh(test::icosphere(4, 3.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-6.0, 6.0);
  for (int k = 0; k < 500; ++k) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const double exact = p.norm() - 3.0;
    // The icosphere lies within 0.006 mm of the radius-3 sphere at 4 subdivisions.
    EXPECT_NEAR(signed_distance(bvh, p), exact, 0.01) << p.transpose();
  }
}

TEST(Bvh, RejectsEmptyAndInvalidMeshes) {
  EXPECT_THROW(Bvh(Mesh{}), InvalidInput);
  Mesh bad = test::icosphere(0);
  bad.faces[0][0] = 99;
  EXPECT_THROW(Bvh{bad}, InvalidInput);
}

}  // namespace
}  // namespace orthoset
