#include "orthoset/gum/base.hpp"

#include <fmt/core.h>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/teeth/solid_check.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

std::string describe(const SolidCheck& c) {
  return fmt::format("manifold {} closed {} outward {} self-intersections {}", c.manifold, c.closed,
                     c.outward, c.self_intersections);
}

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
  EXPECT_LT(p.offset, lowest - o.clearance + 1e-12);  // this arch has no vault below the bottom
  // The trim surface passes trim_clearance above every border vertex and far below every crown.
  EXPECT_GT(p.min_crown_clearance, 2.0);
  const MeshTopology topo(a.mesh);
  for (const auto& loop : boundary_loops(a.mesh, topo)) {
    for (int v : loop) {
      const Vec3& q = a.mesh.positions[static_cast<size_t>(v)];
      EXPECT_GE(trim_height(p, q), q.z() + o.trim_clearance - 1e-9);
    }
  }
  // A height too small to keep the crowns two clearances above the bottom is extended and says so.
  double lowest_crown = 1e9;
  for (size_t v = 0; v < a.mesh.positions.size(); ++v)
    if (parts.vertex_tooth[v] >= 0) lowest_crown = std::min(lowest_crown, a.mesh.positions[v].z());
  o.height = 0.5;
  const BasePlane q = base_plane(a.mesh, parts, Vec3::UnitZ(), o);
  EXPECT_NEAR(q.offset, lowest_crown - 2.0, 1e-12);
  EXPECT_NEAR(q.trim_floor, q.offset + 1.0, 1e-12);
  EXPECT_GT(q.height, 0.5);
  o.height = 0;
  EXPECT_THROW(base_plane(a.mesh, parts, Vec3::UnitZ(), o), InvalidInput);
}

// The properties every based model has: watertight; the trimmed surface lies on or above the trim
// surface; the walls are vertical (each wall vertex lies on the vertical of a cut point); the last ring
// lies on the bottom plane.
void expect_based_solid(const Mesh& surface, const BasePlane& p, const FlatBase& b) {
  const SolidCheck c = check_solid(b.mesh);
  EXPECT_TRUE(c.watertight()) << describe(c);
  EXPECT_NEAR(c.volume, enclosed_volume(b.mesh), 1e-6 * c.volume);
  EXPECT_FALSE(b.mesh.has_normals());
  EXPECT_GE(b.loops, 1);
  const Vec3 up = p.up.normalized();
  int on_bottom = 0;
  for (int v = 0; v < b.mesh.num_vertices(); ++v) {
    const Vec3& q = b.mesh.positions[static_cast<size_t>(v)];
    const double h = q.dot(up);
    if (v < b.surface_vertices) {
      // The trimmed surface never lies below the trim surface (but for the linear interpolation along
      // the cut edges: f is curved on the scale of an edge).
      EXPECT_GE(h - trim_height(p, q), -0.05);
    } else {
      on_bottom += std::abs(h - p.offset) < 1e-9;
    }
  }
  EXPECT_EQ(3 * on_bottom, b.mesh.num_vertices() - b.surface_vertices);
  EXPECT_LT(b.mesh.num_faces(), surface.num_faces() * 2);
}

// The wall of a single-loop base: the three rings below the cut (0.3 mm below it, 0.3 mm above the
// bottom, on the bottom) stand on one vertical line per point (so each band is made of vertical planar
// quads: even shading), no two consecutive points closer than 0.01 mm (no sliver faces), and the wall
// faces below the top band are oriented outward like the surface (the solid check's `outward` sees only
// the total volume): their normals point away from the centre of this convex outline.
void expect_clean_wall(const FlatBase& b, const BasePlane& p) {
  ASSERT_EQ(b.loops, 1);
  const int n = (b.mesh.num_vertices() - b.surface_vertices) / 3;
  auto ring = [&](int r, int k) -> const Vec3& {
    return b.mesh.positions[static_cast<size_t>(b.surface_vertices + r * n + (k + n) % n)];
  };
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int k = 0; k < n; ++k) centre += ring(2, k).head<2>() / n;
  for (int k = 0; k < n; ++k) {
    EXPECT_NEAR((ring(0, k) - ring(1, k)).head<2>().norm(), 0.0, 1e-9);
    EXPECT_NEAR((ring(1, k) - ring(2, k)).head<2>().norm(), 0.0, 1e-9);
    EXPECT_NEAR(ring(1, k).z(), p.offset + 0.3, 1e-9);
    EXPECT_NEAR(ring(2, k).z(), p.offset, 1e-9);
    EXPECT_GT((ring(2, k + 1) - ring(2, k)).norm(), 0.01);
  }
  // The wall faces follow the surface's faces, 6 per point (2 per band).
  const int first_wall_face = b.surface_faces;
  int inward = 0;
  for (int f = first_wall_face; f < first_wall_face + 6 * n; ++f) {
    if ((f - first_wall_face) % 6 < 2) continue;  // the top band joins the cut's jags to the outline
    const Face& t = b.mesh.faces[static_cast<size_t>(f)];
    const Vec3& a = b.mesh.positions[static_cast<size_t>(t[0])];
    const Vec3 nrm = (b.mesh.positions[static_cast<size_t>(t[1])] - a)
                         .cross(b.mesh.positions[static_cast<size_t>(t[2])] - a);
    if (nrm.norm() < 1e-12) continue;
    inward += nrm.head<2>().dot(a.head<2>() - centre) < 0;
  }
  EXPECT_EQ(inward, 0);
}

TEST(Base, ClosesAnOpenArchIntoAWatertightSolidWithAFlatBottom) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const BasePlane p = base_plane(a.mesh, parts, Vec3::UnitZ());
  const FlatBase b = add_flat_base(a.mesh, p);
  expect_based_solid(a.mesh, p, b);
  EXPECT_EQ(b.loops, 1);
  EXPECT_EQ(b.dropped_faces, 0);
  // Only the border strip is trimmed: fewer faces than four rows of grid cells around the border.
  EXPECT_GT(b.trimmed_faces, 0);
  EXPECT_LT(b.trimmed_faces, 4 * 2 * 2 * (160 + 80));
  expect_clean_wall(b, p);
}

// A jagged border (the surface's cross-section zigzags by ±0.1 mm from one border vertex to the next,
// like a marching-cubes or scanner edge): the wall below the first 0.3 mm band follows a smoothed
// outline, so it does not repeat the zigzag (which shades as vertical stripes).
TEST(Base, WallDoesNotRepeatTheJagsOfTheBorder) {
  test::SyntheticArch a = test::synthetic_arch();
  const MeshTopology topo(a.mesh);
  std::vector<char> border(a.mesh.positions.size(), 0);
  for (const auto& loop : boundary_loops(a.mesh, topo))
    for (int v : loop) border[static_cast<size_t>(v)] = 1;
  // Zigzag the two outermost rows sideways, alternating per vertex.
  for (size_t v = 0; v < a.mesh.positions.size(); ++v) {
    bool near_border = border[v] != 0;
    for (int w : topo.vertex_neighbors(static_cast<int>(v)))
      near_border |= border[static_cast<size_t>(w)] != 0;
    if (!near_border) continue;
    Vec3& q = a.mesh.positions[v];
    const double s = (static_cast<int>(std::round(q.x() / 0.4 + q.y() / 0.4)) % 2 == 0) ? 0.1 : -0.1;
    q.x() += s;
    q.y() += s;
  }
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const BasePlane p = base_plane(a.mesh, parts, Vec3::UnitZ());
  const FlatBase b = add_flat_base(a.mesh, p);
  expect_based_solid(a.mesh, p, b);
  EXPECT_TRUE(b.smoothed_wall);
  expect_clean_wall(b, p);
  // The smoothed outline turns by less than 15° at every point but near the four corners of this
  // rectangular arch (raw: the zigzag turns by up to 90°).
  const int n = (b.mesh.num_vertices() - b.surface_vertices) / 3;
  int sharp = 0;
  for (int k = 0; k < n; ++k) {
    auto at = [&](int i) {
      return b.mesh.positions[static_cast<size_t>(b.mesh.num_vertices() - n + (i + n) % n)].head<2>();
    };
    const Eigen::Vector2d d0 = at(k) - at(k - 1), d1 = at(k + 1) - at(k);
    const double turn = std::acos(std::clamp(d0.normalized().dot(d1.normalized()), -1.0, 1.0)) * 180 / M_PI;
    sharp += turn > 15.0;
  }
  EXPECT_LE(sharp, 4 * 8);
}

// A border that curls under itself (seen from above, the last 2 mm of the labial gum fold back under
// the gum): walls extruded from that border would cross the gum; the trimmed base is still a solid.
TEST(Base, FoldedBorderStillGivesAWatertightSolid) {
  test::SyntheticArch a = test::synthetic_arch();
  const double fold = -22.0;  // mm: rows labial of this fold back under it, 1 mm down per mm
  auto gum_z = [](double x, double y) {
    const double ya = -0.015 * x * x;
    return 4.0 * std::exp(-(y - ya) * (y - ya) / 30.0);
  };
  for (Vec3& q : a.mesh.positions) {
    if (q.y() >= fold) continue;
    const double d = fold - q.y();
    q = Vec3(q.x(), fold + 0.8 * d, gum_z(q.x(), fold) - d);
  }
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  ASSERT_EQ(self_intersecting_faces(a.mesh).size(), 0u);
  const BasePlane p = base_plane(a.mesh, parts, Vec3::UnitZ());
  const FlatBase b = add_flat_base(a.mesh, p);
  expect_based_solid(a.mesh, p, b);
  EXPECT_EQ(b.loops, 1);
  // The folded tip is cut away (the trimmed surface ends above the old border) and the rest of the
  // overhang stays: the cut passes within 0.5 mm of the folded border's height.
  double lowest = 1e9;
  for (const Vec3& q : b.mesh.positions)
    if (q.z() > p.offset + 1.0) lowest = std::min(lowest, q.z() - gum_z(q.x(), fold));
  EXPECT_GT(lowest, -2.5);
  EXPECT_LT(lowest, -1.5);
}

// A palate vault reaching 25 mm below the gum: the base keeps the asked height (the bottom is not
// lowered to clear the vault); the vault is cut flat 1 mm above the bottom and closed by a flat cap
// facing up, and the model is a watertight solid.
TEST(Base, DeepVaultIsCutFlatAndTheBaseKeepsItsHeight) {
  test::SyntheticArch a = test::synthetic_arch();
  for (Vec3& q : a.mesh.positions) {
    const double r2 = q.x() * q.x() + (q.y() + 10.0) * (q.y() + 10.0);  // inside the arch
    q.z() -= 25.0 * std::exp(-r2 / 9.0);
  }
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const BasePlane p = base_plane(a.mesh, parts, Vec3::UnitZ());
  EXPECT_NEAR(p.height, 16.0, 1e-12);
  const FlatBase b = add_flat_base(a.mesh, p);
  expect_based_solid(a.mesh, p, b);
  EXPECT_EQ(b.loops, 2);  // the border and the vault's cut
  int cap_faces = 0;
  for (size_t f = static_cast<size_t>(b.surface_faces); f < b.mesh.faces.size(); ++f) {
    const Face& t = b.mesh.faces[f];
    bool on_floor = true;
    for (int v : t)
      on_floor = on_floor && std::abs(b.mesh.positions[static_cast<size_t>(v)].z() - p.trim_floor) < 1e-9;
    if (!on_floor) continue;
    const Vec3& o = b.mesh.positions[static_cast<size_t>(t[0])];
    const Vec3 n = (b.mesh.positions[static_cast<size_t>(t[1])] - o)
                       .cross(b.mesh.positions[static_cast<size_t>(t[2])] - o);
    EXPECT_GT(n.z(), 0.0);  // the cap faces up, out of the solid
    ++cap_faces;
  }
  EXPECT_GT(cap_faces, 10);
}

TEST(Base, RefusesClosedSurfaces) {
  const Mesh sphere = test::icosphere(1);
  BasePlane p;
  p.offset = -5;
  EXPECT_THROW(add_flat_base(sphere, p), TopologyError);
}

}  // namespace
}  // namespace orthoset
