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
  // The surface is untouched; the new vertices all lie on the bottom plane.
  for (int v = 0; v < a.mesh.num_vertices(); ++v)
    EXPECT_EQ(solid.positions[static_cast<size_t>(v)], a.mesh.positions[static_cast<size_t>(v)]);
  for (int v = a.mesh.num_vertices(); v < solid.num_vertices(); ++v) {
    EXPECT_NEAR(solid.positions[static_cast<size_t>(v)].z(), p.offset, 1e-9);
  }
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
