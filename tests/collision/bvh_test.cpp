#include "orthoset/collision/bvh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "collision_fixtures.hpp"
#include "orthoset/collision/distance.hpp"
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
  for (BvhSplit split : {BvhSplit::kSurfaceArea, BvhSplit::kMedian})
    for (BoundingVolume v : {BoundingVolume::kObb, BoundingVolume::kAabb})
      for (int leaf : {1, 2}) {
        const Bvh bvh(m, {v, leaf, split});
        expect_bounds_hold(bvh);
        EXPECT_EQ(static_cast<int>(bvh.triangles().size()), m.num_faces());
        // median: balanced (log2 of the faces, plus one); the surface-area cuts may be uneven
        EXPECT_LE(bvh.depth(), split == BvhSplit::kMedian ? 12 : 24) << m.num_faces();
      }
}

// Vertices of node i's subtree (body frame).
void subtree_vertices(const Bvh& bvh, int i, std::vector<Vec3>* out) {
  const BvhNode& n = bvh.nodes()[static_cast<size_t>(i)];
  if (!n.leaf()) {
    subtree_vertices(bvh, n.first, out);
    subtree_vertices(bvh, n.first + 1, out);
    return;
  }
  for (int t = n.first; t < n.first + n.count; ++t)
    for (const Vec3& v : bvh.triangles()[static_cast<size_t>(t)]) out->push_back(v);
}

// The support points (BvhNode::hull_x, box frame) bound every node's support: along 64 random
// directions, no vertex of the subtree lies beyond the points' support plus hull_eps; and they are
// tight: small nodes' eps is a small part of their size (most are 0: all vertices kept), the
// points' support reaches the true one within eps, and on a curved patch the points' support along
// the diagonals is well inside the box's.
TEST(Bvh, SupportPointsBoundEveryNodesSupportAndAreTight) {
  const Mesh m = test::synthetic_tooth(3, Vec3(4, 5, 6));
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (BoundingVolume v : {BoundingVolume::kObb, BoundingVolume::kAabb})
    for (int leaf : {1, 2}) {
      const Bvh bvh(m, {v, leaf});
      int small = 0, exact = 0, tighter = 0, directions = 0;
      double worst_eps = 0.0;
      for (int i = 0; i < static_cast<int>(bvh.nodes().size()); ++i) {
        const BvhNode& n = bvh.nodes()[static_cast<size_t>(i)];
        std::vector<Vec3> verts;
        subtree_vertices(bvh, i, &verts);
        const bool box = static_cast<int>(verts.size()) > 3 * kSupportTriangles;
        if (!box) {
          ++small;
          exact += n.hull_eps < 1e-6;
          worst_eps = std::max(worst_eps, static_cast<double>(n.hull_eps) / std::max(n.radius, 1e-9));
        }
        for (int k = 0; k < 64; ++k) {
          const Vec3 u = Vec3(g(rng), g(rng), g(rng)).normalized();  // box frame
          double points = -std::numeric_limits<double>::infinity();
          for (size_t j = 0; j < static_cast<size_t>(kSupportPoints); ++j)
            points = std::max(points, u.dot(Vec3(n.hull_x[j], n.hull_y[j], n.hull_z[j])));
          double truth = -std::numeric_limits<double>::infinity();
          for (const Vec3& p : verts) truth = std::max(truth, u.dot(n.axes.transpose() * (p - n.center)));
          EXPECT_LE(truth, points + n.hull_eps + 1e-9) << "node " << i;
          if (!box) {
            EXPECT_GE(truth, points - 1e-5) << "node " << i;  // the points are the node's vertices
            ++directions;
            tighter += points + n.hull_eps < n.half.dot(u.cwiseAbs()) - 0.05 * n.half.norm();
          }
        }
      }
      EXPECT_GT(small, static_cast<int>(bvh.nodes().size()) / 2);
      EXPECT_GT(exact, small / 2);         // nodes of at most 8 vertices keep them all
      EXPECT_LT(worst_eps, 0.5);           // measured 0.12-0.2 of the radius at worst
      EXPECT_GT(tighter, directions / 4);  // the points cut the boxes' corners
    }
}

// Triangles growing by 1.5x each (1e-10 to ~200 mm): the cheapest surface-area cuts peel off the
// largest triangles, so the tree is much deeper than the median's; the median fallback below depth
// 64 bounds it in any case (not reached here: the binned cuts run out first).
TEST(Bvh, UnevenSurfaceAreaCutsStayWithinTheDepthLimit) {
  Mesh m;
  double size = 1e-10;
  for (int k = 0; k < 72; ++k, size *= 1.5) {
    const int i = static_cast<int>(m.positions.size());
    const Vec3 p(size, 0.1 * size, 0.0);
    m.positions.push_back(p);
    m.positions.push_back(p + Vec3(size, 0.0, 0.0));
    m.positions.push_back(p + Vec3(0.0, size, 0.5 * size));
    m.faces.push_back({i, i + 1, i + 2});
  }
  const Bvh bvh(m);
  expect_bounds_hold(bvh);
  const Bvh median(m, {.split = BvhSplit::kMedian});
  EXPECT_LE(median.depth(), 7);
  EXPECT_GT(bvh.depth(), 2 * median.depth());  // uneven cuts
  EXPECT_LE(bvh.depth(), 64 + 7);              // 64 levels of cuts at most, then medians
}

// The surface-area split does what it is for: tighter boxes, so that a distance query bounds fewer
// node pairs than on the median-split tree (same answer).
TEST(Bvh, SurfaceAreaSplitBoundsFewerNodePairsThanTheMedian) {
  const Mesh a = test::synthetic_tooth(4, Vec3(4, 5, 6));
  const Mesh b = test::synthetic_tooth(4, Vec3(4.5, 5, 5.5), 0.2);
  const Bvh sah_a(a), sah_b(b);
  const Bvh med_a(a, {.split = BvhSplit::kMedian}), med_b(b, {.split = BvhSplit::kMedian});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long tests_sah = 0, tests_median = 0;
  for (int k = 0; k < 64; ++k) {
    Pose pb;
    pb.rotation =
        Eigen::AngleAxisd(0.3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    pb.translation = Vec3(10.5 + 0.5 * u(rng), u(rng), u(rng));
    const DistanceResult s = distance(sah_a, Pose{}, sah_b, pb);
    const DistanceResult m = distance(med_a, Pose{}, med_b, pb);
    EXPECT_NEAR(s.distance, m.distance, 1e-9);
    tests_sah += s.node_tests;
    tests_median += m.node_tests;
  }
  EXPECT_LT(tests_sah, tests_median);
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
