#include "orthoset/segmentation/crown_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "orthoset/segmentation/region_growing.hpp"

namespace orthoset {
namespace {

double length(const Eigen::Matrix3d& m, const Vec3& e) {
  return std::sqrt(e.dot(m * e));
}

// Upper right premolars between a canine and a first molar, the arch along x, occlusal z.
TEST(CrownShape, PremolarsReachFartherAcrossTheArchThanAlongIt) {
  const std::vector<PlacedSeed> seeds{{{-7.5, 0, 0}, 13}, {{0, 0.5, 0}, 14}, {{7, 0, 0}, 15},
                                      {{15, 1, 0}, 16},   {{-3, 0, 0}, 0},   {{40, 0, 0}, 36}};
  const std::vector<Eigen::Matrix3d> m = crown_metrics(seeds, Vec3::UnitZ());
  ASSERT_EQ(m.size(), seeds.size());
  // 14 between 13 and 15: the axis is the line 13 -> 15 (x); across it lengths count width / depth.
  EXPECT_NEAR(length(m[1], Vec3::UnitX()), 1.0, 1e-12);
  EXPECT_NEAR(length(m[1], Vec3::UnitY()), typical_crown_width(14) / typical_crown_depth(14), 1e-12);
  EXPECT_NEAR(length(m[1], Vec3::UnitZ()), 1.0, 1e-12);  // occlusal heights count in full
  EXPECT_LT(typical_crown_width(14), typical_crown_depth(14));
  // 15 between 14 and 16: the line 14 -> 16, tilted a little; lengths along it still count in full.
  const Vec3 a = Vec3(15, 1, 0) - Vec3(0, 0.5, 0);
  EXPECT_NEAR(length(m[2], a.normalized()), 1.0, 1e-12);
  EXPECT_LT(length(m[2], Vec3::UnitZ().cross(a).normalized()), 0.8);
  // The ends of the row (13: no 12; 16: no 17), a seed with no number and a lower molar on its own keep
  // plain lengths.
  EXPECT_TRUE(m[0].isZero(0));
  EXPECT_TRUE(m[3].isZero(0));
  EXPECT_TRUE(m[4].isZero(0));
  EXPECT_TRUE(m[5].isZero(0));
}

TEST(CrownShape, RoundTeethAndLowerMolarsKeepPlainLengths) {
  // An upper central incisor is wider than deep, a lower first molar too.
  for (int fdi : {11, 21, 36, 46}) EXPECT_GE(typical_crown_width(fdi), typical_crown_depth(fdi)) << fdi;
  const std::vector<PlacedSeed> seeds{{{-8, 0, 0}, 12}, {{0, 0, 0}, 11}, {{8, 0, 0}, 21}, {{16, 0, 0}, 22}};
  const std::vector<Eigen::Matrix3d> m = crown_metrics(seeds, Vec3::UnitZ());
  EXPECT_TRUE(m[1].isZero(0));
  EXPECT_TRUE(m[2].isZero(0));
  EXPECT_EQ(typical_crown_width(0), 0.0);
  EXPECT_EQ(typical_crown_depth(59), 0.0);
}

// The flood honours a seed's metric: its free area and its size limit become ellipses.
TEST(CrownShape, TheFloodsFreeAreaAndSizeLimitFollowTheMetric) {
  // A flat 24 x 24 mm grid, 0.25 mm spacing, centred on the origin.
  Mesh m;
  const int k = 97;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) m.positions.push_back({-12 + 0.25 * i, -12 + 0.25 * j, 0});
  for (int j = 0; j + 1 < k; ++j)
    for (int i = 0; i + 1 < k; ++i) {
      const int a = j * k + i;
      m.faces.push_back({a, a + 1, a + k + 1});
      m.faces.push_back({a, a + k + 1, a + k});
    }
  const MeshTopology topo(m);
  const int centre = (k / 2) * k + k / 2;
  auto at = [&](double x, double y) {
    return static_cast<size_t>(std::lround((y + 12) / 0.25) * k + std::lround((x + 12) / 0.25));
  };
  Eigen::Matrix3d half_across = Eigen::Matrix3d::Identity();
  half_across(1, 1) = 0.25;  // lengths along y count half
  GrowingOptions o;
  o.size_slope = 0;
  // Free area: everything is a barrier; the seed floods at level 0 within its free radius only.
  {
    const std::vector<double> barrier(m.positions.size(), 1.0);
    Seed round{centre, 1, 100.0, 3.0}, shaped = round;
    shaped.metric = half_across;
    const GrowthState r = grow_regions(m, topo, barrier, std::vector<Seed>{round}, o);
    const GrowthState s = grow_regions(m, topo, barrier, std::vector<Seed>{shaped}, o);
    EXPECT_EQ(r.level[at(2.5, 0)], 0);
    EXPECT_EQ(r.level[at(0, 2.5)], 0);
    EXPECT_GT(r.level[at(0, 4)], 0);
    EXPECT_EQ(s.level[at(2.5, 0)], 0);
    EXPECT_GT(s.level[at(3.5, 0)], 0);  // along x as before
    EXPECT_EQ(s.level[at(0, 5.5)], 0);  // across, twice as far
    EXPECT_GT(s.level[at(0, 6.5)], 0);
  }
  // Size limit: no barrier; beyond its radius (3 mm, straight from the seed) the level rises.
  {
    const std::vector<double> barrier(m.positions.size(), 0.0);
    GrowingOptions so = o;
    so.size_slope = 1.0;
    Seed round{centre, 1, 3.0, 0.0}, shaped = round;
    shaped.metric = half_across;
    const GrowthState r = grow_regions(m, topo, barrier, std::vector<Seed>{round}, so);
    const GrowthState s = grow_regions(m, topo, barrier, std::vector<Seed>{shaped}, so);
    EXPECT_GT(r.level[at(0, 5)], 0);
    EXPECT_EQ(s.level[at(0, 5)], 0);
    EXPECT_GT(s.level[at(4, 0)], 0);
  }
}

}  // namespace
}  // namespace orthoset
