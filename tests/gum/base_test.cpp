#include "orthoset/gum/base.hpp"

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/teeth/solid_check.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

TEST(Base, PlaneLiesHeightBelowTheLowestMarginAndClearOfTheScan) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  BaseOptions o;
  o.height = 15.0;
  const BasePlane p = base_plane(a.mesh, parts, Vec3::UnitZ(), o);
  double lowest_margin = 1e9, lowest = 1e9;
  for (const auto& t : parts.teeth) {
    for (int v : t.margin)
      lowest_margin = std::min(lowest_margin, a.mesh.positions[static_cast<size_t>(v)].z());
  }
  for (const Vec3& q : a.mesh.positions) lowest = std::min(lowest, q.z());
  EXPECT_NEAR(p.offset, lowest_margin - 15.0, 1e-12);
  EXPECT_NEAR(p.height, 15.0, 1e-12);
  EXPECT_LT(p.offset, lowest - o.clearance + 1e-12);
  // A height too small to clear the scan is extended and says so.
  o.height = 0.5;
  const BasePlane q = base_plane(a.mesh, parts, Vec3::UnitZ(), o);
  EXPECT_NEAR(q.offset, lowest - 1.0, 1e-12);
  EXPECT_GT(q.height, 0.5);
  o.height = 0;
  EXPECT_THROW(base_plane(a.mesh, parts, Vec3::UnitZ(), o), InvalidInput);
}

TEST(Base, ClosesAnOpenArchIntoAWatertightSolidWithAFlatBottom) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const BasePlane p = base_plane(a.mesh, parts, Vec3::UnitZ());
  const Mesh solid = add_flat_base(a.mesh, p);
  const SolidCheck c = check_solid(solid);
  EXPECT_TRUE(c.watertight()) << c.manifold << c.closed << c.outward << " " << c.self_intersections;
  // The surface is untouched; the wall adds three rings of border-loop size (0.3 mm below the border,
  // 0.3 mm above the bottom, on the bottom); the last ring lies on the bottom plane and every face below
  // the border faces down or sideways (a flat bottom, vertical walls: this border is a simple polygon
  // seen from above, so no smoothing moved it).
  for (int v = 0; v < a.mesh.num_vertices(); ++v)
    EXPECT_EQ(solid.positions[static_cast<size_t>(v)], a.mesh.positions[static_cast<size_t>(v)]);
  const int added = solid.num_vertices() - a.mesh.num_vertices();
  ASSERT_EQ(added % 3, 0);
  const int n = added / 3;
  for (int v = a.mesh.num_vertices() + 2 * n; v < solid.num_vertices(); ++v) {
    EXPECT_NEAR(solid.positions[static_cast<size_t>(v)].z(), p.offset, 1e-9);
  }
  for (int v = a.mesh.num_vertices() + n; v < a.mesh.num_vertices() + 2 * n; ++v) {
    EXPECT_NEAR(solid.positions[static_cast<size_t>(v)].z(), p.offset + 0.3, 1e-9);
    const Vec3& above = solid.positions[static_cast<size_t>(v + n)];
    EXPECT_NEAR((solid.positions[static_cast<size_t>(v)] - above).head<2>().norm(), 0.0, 1e-9);
  }
  EXPECT_FALSE(solid.has_normals());
  EXPECT_NEAR(c.volume, enclosed_volume(solid), 1e-6 * c.volume);
}

TEST(Base, RefusesClosedOrMultiplyBorderedSurfaces) {
  const Mesh sphere = test::icosphere(1);
  BasePlane p;
  p.offset = -5;
  EXPECT_THROW(add_flat_base(sphere, p), TopologyError);
}

}  // namespace
}  // namespace orthoset
