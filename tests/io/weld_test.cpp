#include "orthoset/io/weld.hpp"

#include <gtest/gtest.h>

#include <random>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(Weld, ExactMergesEqualPositionsOnlyAndTreatsSignedZerosAsEqual) {
  const std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {-0.0, 0, 0}, {1, 0, 1e-300}, {1, 0, 0}};
  const WeldResult w = weld_points(pts, 0.0);
  EXPECT_EQ(w.positions.size(), 3u);
  EXPECT_EQ(w.remap, (std::vector<int>{0, 1, 0, 2, 1}));
}

TEST(Weld, ToleranceJoinsTheFirstKeptVertexWithinReach) {
  const std::vector<Vec3> pts = {{0, 0, 0}, {0.009, 0, 0}, {0.011, 0, 0}, {0.02, 0, 0}, {5, 5, 5}};
  const WeldResult w = weld_points(pts, 0.01);
  EXPECT_EQ(w.remap, (std::vector<int>{0, 0, 1, 1, 2}));
  EXPECT_EQ(w.positions[1], Vec3(0.011, 0, 0));  // the first of its cluster is kept
}

TEST(Weld, EveryPointEndsWithinToleranceOfItsVertexAndKeptVerticesAreApart) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 base(u(rng) * 10, u(rng) * 10, u(rng) * 10);
    for (int k = 0; k < 3; ++k) pts.push_back(base + Vec3(u(rng), u(rng), u(rng)) * 1e-4);
  }
  const double tol = 1e-3;
  const WeldResult w = weld_points(pts, tol);
  for (size_t i = 0; i < pts.size(); ++i)
    ASSERT_LE((pts[i] - w.positions[static_cast<size_t>(w.remap[i])]).norm(), tol);
  // Kept vertices are pairwise farther than tol (brute force over a sample).
  for (size_t a = 0; a < 300; ++a) {
    for (size_t b = a + 1; b < w.positions.size(); ++b)
      ASSERT_GT((w.positions[a] - w.positions[b]).norm(), tol);
  }
  EXPECT_EQ(w.positions.size(), 3000u);
}

TEST(Weld, WeldVerticesRestoresASplitSphere) {
  Mesh m = test::icosphere(2);
  Mesh soup;
  for (const Face& f : m.faces) {
    const int b = soup.num_vertices();
    for (int v : f) soup.positions.push_back(m.positions[static_cast<size_t>(v)]);
    soup.faces.push_back({b, b + 1, b + 2});
  }
  weld_vertices(soup, 0.0);
  EXPECT_EQ(soup.num_vertices(), m.num_vertices());
  EXPECT_TRUE(manifold_report(soup).is_watertight());
}

TEST(Weld, RejectsNegativeOrNanTolerance) {
  EXPECT_THROW(weld_points({}, -1.0), InvalidInput);
  EXPECT_THROW(weld_points({}, std::nan("")), InvalidInput);
}

}  // namespace
}  // namespace orthoset
