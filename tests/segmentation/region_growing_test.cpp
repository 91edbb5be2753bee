#include "orthoset/segmentation/region_growing.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(RegionGrowing, WallSeparatesTheSeeds) {
  const Mesh m = test::icosphere(4, 10.0);
  const MeshTopology topo(m);
  std::vector<double> barrier(m.positions.size(), 0.0);
  for (size_t v = 0; v < barrier.size(); ++v)
    if (std::abs(m.positions[v].z() - 3.0) < 0.6) barrier[v] = 5.0;  // a groove ring above the equator
  int north = 0, south = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (m.positions[static_cast<size_t>(v)].z() > m.positions[static_cast<size_t>(north)].z()) north = v;
    if (m.positions[static_cast<size_t>(v)].z() < m.positions[static_cast<size_t>(south)].z()) south = v;
  }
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
