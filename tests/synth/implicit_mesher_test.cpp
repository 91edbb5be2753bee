#include "orthoset/synth/implicit_mesher.hpp"

#include <cmath>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(ImplicitMesher, SphereIsWatertightOutwardAndAccurate) {
  const Vec3 c(1.3, -0.7, 2.1);
  const double r = 5.0;
  ImplicitMeshOptions o;
  o.voxel_size = 0.25;
  o.bounds.extend(c - Vec3::Constant(r + 1));
  o.bounds.extend(c + Vec3::Constant(r + 1));
  const Mesh m = mesh_implicit([&](const Vec3& p) { return (p - c).norm() - r; }, o);
  const ManifoldReport rep = manifold_report(m);
  EXPECT_TRUE(rep.is_watertight());
  EXPECT_EQ(rep.components, 1);
  const double volume = enclosed_volume(m);
  EXPECT_NEAR(volume, 4.0 / 3.0 * M_PI * r * r * r, 0.01 * volume);
  for (const Vec3& p : m.positions) EXPECT_NEAR((p - c).norm(), r, 0.02);
}

TEST(ImplicitMesher, TwoSeparateBodiesGiveTwoComponents) {
  ImplicitMeshOptions o;
  o.voxel_size = 0.3;
  o.bounds.extend(Vec3(-4, -4, -4));
  o.bounds.extend(Vec3(14, 4, 4));
  const Mesh m = mesh_implicit(
      [](const Vec3& p) { return std::min((p).norm() - 2.0, (p - Vec3(10, 0, 0)).norm() - 3.0); }, o);
  const ManifoldReport rep = manifold_report(m);
  EXPECT_TRUE(rep.is_watertight());
  EXPECT_EQ(rep.components, 2);
}

TEST(ImplicitMesher, RejectsBadOptions) {
  ImplicitMeshOptions o;
  o.voxel_size = 0;
  o.bounds.extend(Vec3::Zero());
  o.bounds.extend(Vec3::Ones());
  EXPECT_THROW(mesh_implicit([](const Vec3& p) { return p.norm() - 0.5; }, o), InvalidInput);
  o.voxel_size = 0.1;
  o.bounds = BoundingBox{};
  EXPECT_THROW(mesh_implicit([](const Vec3& p) { return p.norm() - 0.5; }, o), InvalidInput);
}

}  // namespace
}  // namespace orthoset
