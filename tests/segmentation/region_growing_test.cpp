#include "orthoset/segmentation/region_growing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "test_support.hpp"

namespace orthoset {
namespace {

// The highest and the lowest vertex along z (the first of equals).
std::pair<int, int> poles(const Mesh& m) {
  int north = 0, south = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (m.positions[static_cast<size_t>(v)].z() > m.positions[static_cast<size_t>(north)].z()) north = v;
    if (m.positions[static_cast<size_t>(v)].z() < m.positions[static_cast<size_t>(south)].z()) south = v;
  }
  return {north, south};
}

TEST(RegionGrowing, WallSeparatesTheSeeds) {
  const Mesh m = test::icosphere(4, 10.0);
  const MeshTopology topo(m);
  std::vector<double> barrier(m.positions.size(), 0.0);
  for (size_t v = 0; v < barrier.size(); ++v)
    if (std::abs(m.positions[v].z() - 3.0) < 0.6) barrier[v] = 5.0;  // a groove ring above the equator
  const auto [north, south] = poles(m);
  GrowingOptions o;
  o.tooth_radius = 100;  // no size limit for this test
  const std::vector<Seed> seeds{{north, 1}, {south, 0}};
  const GrowthState st = grow_regions(m, topo, barrier, seeds, o);
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double z = m.positions[static_cast<size_t>(v)].z();
    if (z > 3.7) {
      EXPECT_EQ(st.labels[static_cast<size_t>(v)], 1);
    }
    if (z < 2.3) {
      EXPECT_EQ(st.labels[static_cast<size_t>(v)], 0);
    }
  }
}

// The wall rule (GrowingOptions::teeth_yield_at_walls): a cell without a seed, walled off from the tooth
// above and from the gingiva below, goes to the gingiva, though the tooth is nearer (with the rule off it
// is the tooth's). A walled cell inside the tooth's own region stays the tooth's: the gingiva cannot reach
// it but through the tooth.
TEST(RegionGrowing, ACellBehindAWallOnEachSideGoesToTheGingiva) {
  const Mesh m = test::icosphere(4, 10.0);
  const MeshTopology topo(m);
  const auto [north, south] = poles(m);
  GrowingOptions o;
  o.tooth_radius = 100;  // no size limit for this test
  // Walls: the tooth's outline at z = 6, the cell's lower edge at z = 2 and a small ring on the tooth's cap,
  // about 4.4 mm from its seed (beyond the free radius and wall_yield_radius).
  const Vec3 cusp = 10.0 * Vec3(std::sin(0.44), 0.0, std::cos(0.44));
  std::vector<double> barrier(m.positions.size(), 0.0);
  for (size_t v = 0; v < barrier.size(); ++v) {
    const Vec3& p = m.positions[v];
    if (std::abs(p.z() - 6.0) < 0.5 || std::abs(p.z() - 2.0) < 0.5 || std::abs((p - cusp).norm() - 1.3) < 0.4)
      barrier[v] = o.wall;
  }
  const std::vector<Seed> seeds{{north, 1}, {south, 0}};
  auto cell_labels = [&](const GrowingOptions& opt) {
    const GrowthState st = grow_regions(m, topo, barrier, seeds, opt);
    std::map<int, int> between, ringed;
    for (size_t v = 0; v < barrier.size(); ++v) {
      if (barrier[v] > 0) continue;
      const Vec3& p = m.positions[v];
      if (p.z() > 2.5 && p.z() < 5.5) ++between[st.labels[v]];
      if ((p - cusp).norm() < 0.9) ++ringed[st.labels[v]];
    }
    return std::pair{between, ringed};
  };
  const auto [between, ringed] = cell_labels(o);
  ASSERT_EQ(between.size(), 1u);
  EXPECT_EQ(between.begin()->first, 0);  // the gingiva
  ASSERT_EQ(ringed.size(), 1u);
  EXPECT_EQ(ringed.begin()->first, 1);
  GrowingOptions off = o;
  off.teeth_yield_at_walls = false;
  const auto [between_off, ringed_off] = cell_labels(off);
  ASSERT_EQ(between_off.size(), 1u);
  EXPECT_EQ(between_off.begin()->first, 1);  // the nearer seed's
  EXPECT_EQ(ringed_off, ringed);
}

// The wall rule's margin (GrowingOptions::wall_yield_margin): the cell still goes to the gingiva when the
// gingiva's wall is the sharper one, by more than one level_step (a labial collar under a sharp line: 0.57
// vs 0.76-0.78 1/mm on `orthoset synth --jaw upper --seed 10`, docs/segmentation.md, "Synthetic sweep at
// the default resolution, round 15"). With a margin of one level (the rule's first form) it is the tooth's.
TEST(RegionGrowing, ACellBehindASharperGumWallStillGoesToTheGingiva) {
  const Mesh m = test::icosphere(4, 10.0);
  const MeshTopology topo(m);
  const auto [north, south] = poles(m);
  GrowingOptions o;
  o.tooth_radius = 100;  // no size limit for this test
  // Walls (thinned boundary: o.wall plus the concavity): the tooth's outline at z = 6 (0.55 1/mm), the
  // cell's lower edge at z = 2 (0.8 1/mm, three levels above).
  std::vector<double> barrier(m.positions.size(), 0.0);
  for (size_t v = 0; v < barrier.size(); ++v) {
    const Vec3& p = m.positions[v];
    if (std::abs(p.z() - 6.0) < 0.5) barrier[v] = o.wall + 0.55;
    if (std::abs(p.z() - 2.0) < 0.5) barrier[v] = o.wall + 0.8;
  }
  const std::vector<Seed> seeds{{north, 1}, {south, 0}};
  auto between = [&](const GrowingOptions& opt) {
    const GrowthState st = grow_regions(m, topo, barrier, seeds, opt);
    std::map<int, int> count;
    for (size_t v = 0; v < barrier.size(); ++v)
      if (barrier[v] == 0 && m.positions[v].z() > 2.5 && m.positions[v].z() < 5.5) ++count[st.labels[v]];
    return count;
  };
  const auto cell = between(o);
  ASSERT_EQ(cell.size(), 1u);
  EXPECT_EQ(cell.begin()->first, 0);  // the gingiva
  GrowingOptions one_level = o;
  one_level.wall_yield_margin = 0;
  const auto cell_one = between(one_level);
  ASSERT_EQ(cell_one.size(), 1u);
  EXPECT_EQ(cell_one.begin()->first, 1);  // the tooth's: 0.55 + one level is below 0.8
}

TEST(RegionGrowing, IncrementalEqualsFullWhenTheChangeIsInside) {
  const Mesh m = test::icosphere(4, 10.0);
  const MeshTopology topo(m);
  std::vector<double> barrier(m.positions.size(), 0.0);
  for (size_t v = 0; v < barrier.size(); ++v) barrier[v] = 0.5 + 0.5 * std::sin(m.positions[v].x());
  std::vector<Seed> seeds{{0, 1}, {5, 2}, {11, 0}};
  GrowingOptions o;
  GrowthState st = grow_regions(m, topo, barrier, seeds, o);
  // Move seed 2 and re-grow only its region (plus unreached vertices).
  seeds[1].vertex = 7;
  std::vector<char> mask(m.positions.size(), 0);
  for (size_t v = 0; v < mask.size(); ++v)
    mask[v] = st.labels[v] == 2 || st.labels[v] == 1 || st.labels[v] == 0;
  regrow_regions(m, topo, barrier, seeds, mask, st, o);
  const GrowthState full = grow_regions(m, topo, barrier, seeds, o);
  EXPECT_EQ(st.labels, full.labels);
}

}  // namespace
}  // namespace orthoset
