// Each defect is built on purpose, then repair must report it and the result must be free of it.
#include "orthoset/repair/repair.hpp"

#include <algorithm>
#include <random>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/repair/faces.hpp"
#include "orthoset/repair/fill_holes.hpp"
#include "orthoset/repair/orient.hpp"
#include "orthoset/repair/weld.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// Every face with its own three corners, as STL stores it.
Mesh soup(const Mesh& m) {
  Mesh s;
  for (const Face& f : m.faces) {
    const int base = s.num_vertices();
    for (int v : f) s.positions.push_back(m.positions[static_cast<size_t>(v)]);
    s.faces.push_back({base, base + 1, base + 2});
  }
  return s;
}

Mesh append(Mesh a, const Mesh& b) {
  const int base = a.num_vertices();
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (Face f : b.faces) {
    for (int& v : f) v += base;
    a.faces.push_back(f);
  }
  return a;
}

// The vertex closest to p.
int nearest(const Mesh& m, const Vec3& p) {
  int best = 0;
  for (int v = 1; v < m.num_vertices(); ++v) {
    if ((m.positions[static_cast<size_t>(v)] - p).norm() <
        (m.positions[static_cast<size_t>(best)] - p).norm())
      best = v;
  }
  return best;
}

// Corner positions of every face, rotated to start at the lexicographically smallest corner: compares
// oriented faces across vertex renumbering and cyclic rotation.
std::vector<std::array<Vec3, 3>> corners(const Mesh& m) {
  auto less = [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::vector<std::array<Vec3, 3>> out;
  for (const Face& f : m.faces) {
    std::array<Vec3, 3> c{m.positions[static_cast<size_t>(f[0])], m.positions[static_cast<size_t>(f[1])],
                          m.positions[static_cast<size_t>(f[2])]};
    std::rotate(c.begin(), std::min_element(c.begin(), c.end(), less), c.end());
    out.push_back(c);
  }
  return out;
}

// Removes the faces around vertex v: a hole bounded by v's one-ring.
Mesh punch_hole(Mesh m, int v) {
  std::erase_if(m.faces, [v](const Face& f) { return std::find(f.begin(), f.end(), v) != f.end(); });
  return m;
}

TEST(Repair, CleanSphereIsLeftAlone) {
  Mesh m = test::icosphere(3, 10.0);
  const Mesh before = m;
  const RepairReport r = repair_mesh(m, {.max_hole_perimeter = 5.0});
  EXPECT_TRUE(r.before.is_watertight());
  EXPECT_TRUE(r.after.is_watertight());
  EXPECT_EQ(m.faces, before.faces);
  EXPECT_EQ(m.positions, before.positions);
  EXPECT_EQ(r.vertices_merged + r.degenerate_faces_removed + r.duplicate_faces_removed + r.faces_flipped, 0);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Repair, MergesExactDuplicateVerticesOfASoup) {
  const Mesh sphere = test::icosphere(3, 10.0);
  Mesh m = soup(sphere);
  m.colors.assign(m.positions.size(), Color{10, 20, 30, 255});
  EXPECT_FALSE(manifold_report(m).is_watertight());
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(m.num_vertices(), sphere.num_vertices());
  EXPECT_EQ(r.vertices_merged, 3 * sphere.num_faces() - sphere.num_vertices());
  EXPECT_TRUE(r.after.is_watertight());
  ASSERT_EQ(m.colors.size(), m.positions.size());
  EXPECT_EQ(m.colors[0], (Color{10, 20, 30, 255}));
  EXPECT_NEAR(enclosed_volume(m), enclosed_volume(sphere), 1e-9);
}

TEST(Repair, MergesWithinTolerance) {
  Mesh m = soup(test::icosphere(2, 10.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(1e-5, 2e-4);  // mm: a sloppy STL exporter
  for (Vec3& p : m.positions) p.x() += jitter(rng);
  Mesh exact = m;
  EXPECT_EQ(merge_duplicate_vertices(exact, 0.0), 0);  // nothing is exactly equal any more
  const RepairReport r = repair_mesh(m, {.merge_tolerance = 1e-3});
  EXPECT_EQ(m.num_vertices(), test::icosphere(2).num_vertices());
  EXPECT_TRUE(r.after.is_watertight());
  EXPECT_THROW(merge_duplicate_vertices(m, -1.0), InvalidInput);
}

TEST(Repair, DropsDegenerateAndDuplicateFaces) {
  Mesh m = test::icosphere(2, 10.0);
  const int n = m.num_faces();
  const Face f0 = m.faces[0], f1 = m.faces[1];
  m.faces.push_back({f0[0], f0[0], f0[1]});  // repeated index
  m.positions.push_back(0.5 *
                        (m.positions[static_cast<size_t>(f0[0])] + m.positions[static_cast<size_t>(f0[1])]));
  m.faces.push_back({f0[0], f0[1], m.num_vertices() - 1});  // zero area (collinear)
  m.faces.push_back(f0);                                    // exact duplicate
  m.faces.push_back({f1[0], f1[2], f1[1]});                 // duplicate with the other orientation
  EXPECT_GT(manifold_report(m).degenerate_faces, 0);
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.degenerate_faces_removed, 2);
  EXPECT_EQ(r.duplicate_faces_removed, 2);
  EXPECT_EQ(m.num_faces(), n);
  EXPECT_EQ(r.unreferenced_vertices_removed, 1);  // the midpoint only the degenerate face used
  EXPECT_TRUE(r.after.is_watertight());
  EXPECT_EQ(r.after.degenerate_faces, 0);
}

TEST(Repair, RemovesUnreferencedVertices) {
  Mesh m = test::icosphere(2, 10.0);
  const int n = m.num_vertices();
  for (int i = 0; i < 5; ++i) m.positions.emplace_back(100.0 + i, 0.0, 0.0);
  m.normals.assign(m.positions.size(), Vec3::UnitZ());
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.before.isolated_vertices, 5);
  EXPECT_EQ(r.unreferenced_vertices_removed, 5);
  EXPECT_EQ(m.num_vertices(), n);
  EXPECT_EQ(m.normals.size(), m.positions.size());
  EXPECT_EQ(r.after.isolated_vertices, 0);
}

TEST(Repair, RemovesSmallDebrisByAreaOrFaceCount) {
  const Mesh arch = test::icosphere(3, 10.0);                   // 1280 faces, ~1250 mm²
  const Mesh crumb = test::icosphere(1, 0.3, Vec3(30, 0, 0));   // 80 faces, ~1.1 mm²
  const Mesh chip = test::box(Vec3(40, 0, 0), Vec3(42, 2, 2));  // 12 faces, 24 mm²
  Mesh m = append(append(arch, crumb), chip);
  ASSERT_EQ(manifold_report(m).components, 3);

  Mesh by_area = m;
  RepairReport r = repair_mesh(by_area, {.min_component_area = 5.0});
  EXPECT_EQ(r.debris_components_removed, 1);
  EXPECT_EQ(r.debris_faces_removed, crumb.num_faces());
  EXPECT_NEAR(r.debris_area_removed, surface_area(crumb), 1e-9);
  EXPECT_EQ(r.after.components, 2);
  EXPECT_EQ(by_area.num_vertices(), arch.num_vertices() + chip.num_vertices());

  Mesh by_faces = m;
  r = repair_mesh(by_faces, {.min_component_faces = 100});
  EXPECT_EQ(r.debris_components_removed, 2);
  EXPECT_EQ(r.after.components, 1);
  EXPECT_EQ(by_faces.num_faces(), arch.num_faces());
  EXPECT_TRUE(r.after.is_watertight());

  Mesh only = test::box(Vec3::Zero(), Vec3::Ones());  // the largest piece always stays
  remove_small_components(only, {.min_area = 1e6});
  EXPECT_EQ(only.num_faces(), 12);
}

TEST(Repair, FixesInconsistentOrientation) {
  Mesh m = test::icosphere(3, 10.0);
  const double volume = enclosed_volume(m);
  for (int f = 0; f < 40; f += 4)
    std::swap(m.faces[static_cast<size_t>(f)][1], m.faces[static_cast<size_t>(f)][2]);
  const RepairReport r = repair_mesh(m);
  EXPECT_GT(r.before.inconsistent_edges, 0);
  EXPECT_EQ(r.faces_flipped, 10);  // the minority goes back, not the rest
  EXPECT_TRUE(r.after.is_watertight());
  EXPECT_NEAR(enclosed_volume(m), volume, 1e-6 * volume);
}

TEST(Repair, TurnsAnInsideOutClosedSurfaceOutward) {
  Mesh m = test::icosphere(2, 10.0);
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  ASSERT_LT(enclosed_volume(m), 0.0);
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.faces_flipped, m.num_faces());
  EXPECT_GT(enclosed_volume(m), 0.0);
}

TEST(Repair, KeepsTheMajorityOrientationOfAnOpenScan) {
  Mesh m = test::icosphere(3, 10.0);
  std::erase_if(m.faces, [&](const Face& f) { return m.positions[static_cast<size_t>(f[0])].z() < -2.0; });
  const Mesh reference = m;
  for (int f = 1; f < 60; f += 6)
    std::swap(m.faces[static_cast<size_t>(f)][1], m.faces[static_cast<size_t>(f)][2]);
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.faces_flipped, 10);
  EXPECT_TRUE(r.after.is_oriented());
  EXPECT_EQ(corners(m), corners(reference));
}

TEST(Repair, ReportsAndCutsANonManifoldEdge) {
  Mesh m = test::icosphere(2, 10.0);
  const Face f0 = m.faces[0];
  m.positions.emplace_back(0.0, 0.0, 0.0);  // a fin inside the sphere on edge f0[0]-f0[1]
  m.faces.push_back({f0[1], f0[0], m.num_vertices() - 1});
  Mesh report_only = m;
  const RepairReport kept = repair_mesh(report_only, {.fix_topology = false});
  EXPECT_EQ(kept.before.non_manifold_edges, 1);
  EXPECT_EQ(kept.after.non_manifold_edges, 1);
  EXPECT_FALSE(kept.warnings.empty());

  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.before.non_manifold_edges, 1);
  EXPECT_EQ(r.after.non_manifold_edges, 0);
  EXPECT_EQ(r.after.non_manifold_vertices, 0);
  EXPECT_GT(r.vertices_duplicated, 0);
  EXPECT_TRUE(r.after.is_oriented());
}

TEST(Repair, CutsANonManifoldVertex) {
  // Two boxes touching in one corner.
  Mesh m = append(test::box(Vec3::Zero(), Vec3::Ones()), test::box(Vec3::Ones(), Vec3::Constant(2.0)));
  merge_duplicate_vertices(m);
  ASSERT_EQ(manifold_report(m).non_manifold_vertices, 1);
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.after.non_manifold_vertices, 0);
  EXPECT_EQ(r.after.components, 2);
  EXPECT_TRUE(r.after.is_watertight());
}

TEST(Repair, FillsSmallHolesOnly) {
  const Mesh sphere = test::icosphere(3, 10.0);  // edges ~1.2 mm
  Mesh m = punch_hole(sphere, nearest(sphere, Vec3(10, 0, 0)));
  m = punch_hole(m, nearest(sphere, Vec3(-10, 0, 0)));
  m = punch_hole(m, nearest(sphere, Vec3(0, 10, 0)));
  // A big hole: the cap z > 8 mm (perimeter ~38 mm).
  std::erase_if(m.faces, [&](const Face& f) { return m.positions[static_cast<size_t>(f[0])].z() > 8.0; });
  const RepairReport r = repair_mesh(m, {.max_hole_perimeter = 10.0});
  EXPECT_EQ(r.before.boundary_loops, 4);
  EXPECT_EQ(r.holes_filled, 3);
  EXPECT_EQ(r.holes_left_open, 1);
  EXPECT_EQ(r.after.boundary_loops, 1);
  EXPECT_TRUE(r.after.is_manifold());
  EXPECT_TRUE(r.after.is_oriented());
  EXPECT_GE(r.hole_faces_added, 3 * 3);  // a pentagon or hexagon ring: 3 or 4 triangles each
  EXPECT_LE(r.hole_faces_added, 3 * 4);
}

TEST(Repair, FilledSphereIsWatertightWithTheRightVolume) {
  const Mesh sphere = test::icosphere(3, 10.0);
  Mesh m = punch_hole(sphere, 50);
  ASSERT_FALSE(manifold_report(m).is_closed());
  const RepairReport r = repair_mesh(m, {.max_hole_perimeter = 10.0});
  EXPECT_EQ(r.holes_filled, 1);
  EXPECT_TRUE(r.after.is_watertight());
  EXPECT_EQ(m.num_vertices(), sphere.num_vertices() - 1);  // the punched centre is unreferenced
  EXPECT_NEAR(enclosed_volume(m), enclosed_volume(sphere), 0.01 * enclosed_volume(sphere));
}

TEST(Repair, WarnsAboutMetresAndRescalesOnRequest) {
  Mesh m = test::icosphere(2, 0.035);  // a 70 mm arch saved in metres
  RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.units.unit, LengthUnit::kMetres);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("metres"), std::string::npos);
  EXPECT_FALSE(r.rescaled);
  r = repair_mesh(m, {.rescale_to_mm = true});
  EXPECT_TRUE(r.rescaled);
  EXPECT_NEAR(bounding_box(m).extent().maxCoeff(), 70.0, 0.5);
}

TEST(Repair, RejectsBadOptionsAndInput) {
  Mesh m = test::icosphere(1);
  EXPECT_THROW(repair_mesh(m, {.merge_tolerance = -1.0}), InvalidInput);
  EXPECT_THROW(repair_mesh(m, {.max_hole_perimeter = -1.0}), InvalidInput);
  m.faces[0][0] = 1000;
  EXPECT_THROW(repair_mesh(m), InvalidInput);
}

}  // namespace
}  // namespace orthoset

namespace orthoset {
namespace {

// Real scans: duplicate seam vertices (alsh-004C), non-manifold edges and a hole whose only
// triangulation would reuse an existing edge (osstem full-resolution scan).
TEST(RepairScan, RealScansComeOutManifoldAndOriented) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto unlabeled = test::shared_dir() / "data" / "unlabeled" / "osstem-temp-unknown.ply";
  const auto seams = test::scans_dir() / "alsh-004C-upper.ply";
  for (const auto& path : {seams, unlabeled}) {
    if (!std::filesystem::exists(path)) continue;
    Mesh m = read_mesh(path);
    const RepairReport r = repair_mesh(m, {.min_component_faces = 100, .max_hole_perimeter = 10.0});
    EXPECT_TRUE(r.after.is_manifold()) << path << ": " << r.after.non_manifold_edges << " non-manifold edges";
    EXPECT_TRUE(r.after.is_oriented()) << path;
    EXPECT_EQ(r.after.degenerate_faces, 0) << path;
    EXPECT_EQ(r.after.isolated_vertices, 0) << path;
    EXPECT_TRUE(r.units.is_millimetres()) << path;
    if (path == seams) {
      EXPECT_GT(r.vertices_merged, 0);
    }
    if (path == unlabeled) {
      EXPECT_GT(r.before.non_manifold_edges, 0);
    }
  }
}

}  // namespace
}  // namespace orthoset
