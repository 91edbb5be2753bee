#include "orthoset/segmentation/thinning.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "orthoset/segmentation/feature_region.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

int count_components(const MeshTopology& topo, const std::vector<char>& flags, char value) {
  std::vector<char> seen(flags.size(), 0);
  int n = 0;
  for (int s = 0; s < topo.num_vertices(); ++s) {
    if (seen[static_cast<size_t>(s)] || flags[static_cast<size_t>(s)] != value) continue;
    ++n;
    std::vector<int> stack{s};
    seen[static_cast<size_t>(s)] = 1;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : topo.vertex_neighbors(v))
        if (!seen[static_cast<size_t>(w)] && flags[static_cast<size_t>(w)] == value) {
          seen[static_cast<size_t>(w)] = 1;
          stack.push_back(w);
        }
    }
  }
  return n;
}

TEST(Thinning, BandAroundSphereBecomesOneRingLoopThatStillSeparates) {
  const Mesh m = test::icosphere(4);
  const MeshTopology topo(m);
  std::vector<char> band(m.positions.size());
  std::vector<double> prio(m.positions.size());
  for (size_t v = 0; v < band.size(); ++v) {
    band[v] = std::abs(m.positions[v].z()) < 0.25;
    prio[v] = std::abs(m.positions[v].z());  // centre of the band is the "most concave"
  }
  const int before = std::count(band.begin(), band.end(), 1);
  ASSERT_EQ(count_components(topo, band, 0), 2);
  std::vector<char> thin = band;
  const int removed = thin_region(topo, prio, thin);
  const int after = std::count(thin.begin(), thin.end(), 1);
  EXPECT_EQ(before - removed, after);
  EXPECT_LT(after, before / 3);
  // Topology kept: one loop, and it still separates north from south.
  EXPECT_EQ(count_components(topo, thin, 1), 1);
  EXPECT_EQ(count_components(topo, thin, 0), 2);
  // One-ring wide: no vertex of the loop can be removed any more, and every loop vertex has a
  // non-loop neighbour (no interior vertices).
  for (int v = 0; v < topo.num_vertices(); ++v) {
    if (!thin[static_cast<size_t>(v)]) continue;
    EXPECT_FALSE(is_simple_vertex(topo, thin, v));
    bool touches_outside = false;
    for (int w : topo.vertex_neighbors(v)) touches_outside = touches_outside || !thin[static_cast<size_t>(w)];
    EXPECT_TRUE(touches_outside);
  }
  // It lies near the band's centre line.
  for (int v = 0; v < topo.num_vertices(); ++v)
    if (thin[static_cast<size_t>(v)]) {
      EXPECT_LT(std::abs(m.positions[static_cast<size_t>(v)].z()), 0.2);
    }
}

TEST(Thinning, BlobWithoutHoleShrinksToAPoint) {
  const Mesh m = test::icosphere(3);
  const MeshTopology topo(m);
  std::vector<char> blob(m.positions.size());
  for (size_t v = 0; v < blob.size(); ++v) blob[v] = m.positions[v].z() > 0.5;
  std::vector<double> prio(m.positions.size(), 0.0);
  thin_region(topo, prio, blob);
  EXPECT_LE(std::count(blob.begin(), blob.end(), 1), 1);
}

// A concave belt round a sphere of radius 10 mm (|z| < 5 mm) with two convex patches in it: one of
// about 4.5 mm² (a cusp ringed by fissures) and one of about 50 mm² (a crown). The small one is filled,
// so the thinned band walls in the two caps and the crown only; with min_hole_area at the speck size
// (the rule off) the cusp keeps a wall loop of its own.
TEST(FeatureRegion, HolesSmallerThanACrownGetNoWall) {
  const Mesh m = test::icosphere(6, 10.0);
  const MeshTopology topo(m);
  const Vec3 cusp(10, 0, 0), crown(-10, 0, 0);
  Curvature c;
  c.k_min.assign(m.positions.size(), 0.1);
  c.k_max.assign(m.positions.size(), 0.1);
  std::vector<double> priority(m.positions.size());
  int in_cusp = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const Vec3& p = m.positions[v];
    const bool band = std::abs(p.z()) < 5 && (p - cusp).norm() > 1.2 && (p - crown).norm() > 4.0;
    c.k_min[v] = band ? -1.0 : 0.1;
    priority[v] = -std::abs(p.z());  // the equator is the band's most concave line
    in_cusp += (p - cusp).norm() <= 1.2;
  }
  ASSERT_GT(in_cusp, 3);
  auto walled = [&](double min_hole_area) {
    FeatureOptions o;
    o.min_hole_area = min_hole_area;
    std::vector<char> region = concave_feature_region(m, topo, c, o);
    thin_region(topo, priority, region);
    return count_components(topo, region, 0);  // the areas the thinned walls enclose
  };
  EXPECT_EQ(walled(FeatureOptions{}.min_hole_area), 3);  // north cap, south cap, crown
  EXPECT_EQ(walled(1.5), 4);                             // and the cusp
  FeatureOptions o;
  const std::vector<char> region = concave_feature_region(m, topo, c, o);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    if ((m.positions[v] - cusp).norm() <= 1.2) {
      EXPECT_EQ(region[v], 1) << v;
    }
    if ((m.positions[v] - crown).norm() <= 3.0) {
      EXPECT_EQ(region[v], 0) << v;
    }
  }
}

}  // namespace
}  // namespace orthoset
