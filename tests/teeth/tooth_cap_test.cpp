#include "orthoset/teeth/tooth_cap.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <array>

#include <algorithm>
#include <filesystem>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"

#include "orthoset/mesh/measures.hpp"
#include "orthoset/teeth/solid_check.hpp"
#include "orthoset/teeth/tooth_frame.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

void expect_solid_keeps_crown(const ToothPart& tooth, const ToothSolid& solid) {
  ASSERT_GE(solid.mesh.num_vertices(), tooth.crown.num_vertices());
  for (int v = 0; v < tooth.crown.num_vertices(); ++v) {
    EXPECT_EQ(solid.mesh.positions[static_cast<size_t>(v)], tooth.crown.positions[static_cast<size_t>(v)]);
  }
  for (int f = 0; f < tooth.crown.num_faces(); ++f) {
    EXPECT_EQ(solid.mesh.faces[static_cast<size_t>(f)], tooth.crown.faces[static_cast<size_t>(f)]);
  }
  EXPECT_GT(solid.mesh.num_faces(), tooth.crown.num_faces());
}

TEST(ToothCap, SyntheticCrownsBecomeWatertightSolids) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const auto solids = tooth_solids(parts);
  ASSERT_EQ(solids.size(), parts.teeth.size());
  const ArchFrames frames = tooth_frames(a.mesh, parts);
  for (size_t t = 0; t < solids.size(); ++t) {
    SCOPED_TRACE(solids[t].fdi);
    expect_solid_keeps_crown(parts.teeth[t], solids[t]);
    const SolidCheck c = check_solid(solids[t].mesh);
    EXPECT_TRUE(c.watertight()) << "manifold " << c.manifold << " closed " << c.closed << " outward "
                                << c.outward << " self-intersections " << c.self_intersections;
    // A dome of radius 3.8 mm and 5.5 mm height holds at least the half-ellipsoid's volume above the margin.
    EXPECT_GT(c.volume, 0.5 * (4.0 / 3.0) * M_PI * 3.6 * 3.6 * 5.0 * 0.9);
    // The cap closes toward the root: its new vertices lie apical of the margin plane (or on it).
    double lowest_margin = 1e9;
    for (int v : parts.teeth[t].margin)
      lowest_margin = std::min(lowest_margin, a.mesh.positions[static_cast<size_t>(v)].dot(frames.occlusal));
    for (int v = solids[t].crown_vertices; v < solids[t].mesh.num_vertices(); ++v) {
      EXPECT_LT(solids[t].mesh.positions[static_cast<size_t>(v)].dot(frames.occlusal), lowest_margin + 2.0);
    }
  }
}

// Real crowns of the four clean scans and of every 2nd labelled scan that is one manifold piece and that
// the extraction cuts cleanly: every solid is closed, manifold and outward, and the cap never cuts the
// crown (the only self-intersections left are those already inside the scanned crown surface, scan
// defects), with one known exception, asserted as such so that a fix shows: tooth 25 of
// t3ds-3SVY023X-upper. Its margin loop (69 points) folds over itself: seen along any axis (margin plane
// normal, crown centre to margin centre, the arch's occlusal axis) it crosses itself, one stretch of it
// runs into the middle of the opening 3.5 mm occlusal of the rest (a wedge of gum-labelled faces reaching
// into the crown) and another passes twice over the same sector at two heights. Every cap spanning such an
// opening crosses the crown (faired 15 pairs, root stub 53-58; CGAL's unrestricted triangulation search
// gives the same 15).
TEST(ToothCap, RealCrownsBecomeWatertightSolids) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  std::vector<std::string> ids = test::clean_scan_ids();
  std::vector<std::string> all;
  for (const auto& e : std::filesystem::directory_iterator(test::scans_dir())) {
    if (e.path().extension() == ".ply") all.push_back(e.path().stem().string());
  }
  std::sort(all.begin(), all.end());
  for (size_t k = 0; k < all.size(); k += 2) {
    if (std::find(ids.begin(), ids.end(), all[k]) == ids.end()) ids.push_back(all[k]);
  }
  int crowns = 0, watertight = 0, scans = 0;
  std::array<int, 6> caps{};
  for (const std::string& id : ids) {
    SCOPED_TRACE(id);
    const test::Scan s = test::load_scan(id);
    const ManifoldReport input = manifold_report(s.mesh);
    if (!input.is_manifold() || input.components != 1) continue;  // repair first (orthoset repair)
    ArchParts parts;
    try {
      parts = extract_parts(s.mesh, s.labels);
    } catch (const TopologyError&) {
      continue;  // refused by the extraction (handles, holes in a crown)
    }
    ++scans;
    for (const ToothPart& tooth : parts.teeth) {
      SCOPED_TRACE(tooth.fdi);
      const ToothSolid solid = close_tooth(tooth);
      expect_solid_keeps_crown(tooth, solid);
      const SolidCheck c = check_solid(solid.mesh);
      const size_t in_crown = self_intersecting_faces(tooth.crown).size();
      EXPECT_TRUE(c.manifold && c.closed && c.outward);
      // mm³: a lower incisor holds more than 10; the smallest labelled crown of the sample (24 of
      // t3ds-01A6HAN6-upper, a sliver of a crown) 2.6.
      EXPECT_GT(c.volume, 1.0);
      ++crowns;
      ++caps[static_cast<size_t>(solid.cap)];
      if (solid.cap == 5)
        fmt::print("{} tooth {}: inner shell, volume {:.1f} mm³ = {:.2f} mm x the crown's area\n", id,
                   tooth.fdi, c.volume, c.volume / surface_area(tooth.crown));
      // The cap adds no intersection: any left are the scan's own, inside the crown surface.
      EXPECT_EQ(static_cast<size_t>(c.self_intersections), in_crown);
      watertight += c.watertight();
    }
  }
  fmt::print(
      "{} crowns of {} scans: {} watertight; caps faired C1 / C0 / refined / plain / stub / shell: {}\n",
      crowns, scans, watertight, fmt::join(caps, " / "));
  EXPECT_EQ(watertight, crowns);
  EXPECT_GE(scans, 20);  // 23 of the 4 + 79 scans qualify
}

// A synthetic crown with a gum wedge: a sector 40° wide cut out of it from the margin up to 85 % of its
// height, so the margin loop runs up one side of the wedge, across its tip and down the other. Whatever
// cap close_tooth picks, the solid is watertight and keeps the crown; the inner shell (the last cap, which
// needs no surface spanning the loop) is watertight for every thickness tried, holds area x thickness, and
// its new vertices lie the thickness inside the crown.
TEST(ToothCap, CrownWithAGumWedgeBecomesAWatertightSolid) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const ToothPart& whole = parts.teeth.front();
  Vec3 base = Vec3::Zero(), centre = Vec3::Zero();
  for (int v : whole.margin) base += a.mesh.positions[static_cast<size_t>(v)];
  base /= static_cast<double>(whole.margin.size());
  for (const Vec3& p : whole.crown.positions) centre += p;
  centre /= static_cast<double>(whole.crown.positions.size());
  const Vec3 axis = (centre - base).normalized();
  double top = 0;
  for (const Vec3& p : whole.crown.positions) top = std::max(top, (p - base).dot(axis));
  const Vec3 side = axis.unitOrthogonal(), side2 = axis.cross(side);
  // The wedged crown: faces outside the sector, re-indexed.
  ToothPart tooth;
  tooth.fdi = whole.fdi;
  std::vector<int> local(whole.crown.positions.size(), -1);
  for (const Face& f : whole.crown.faces) {
    Vec3 m = Vec3::Zero();
    for (int v : f) m += whole.crown.positions[static_cast<size_t>(v)] / 3.0;
    const Vec3 d = m - base;
    const double angle = std::atan2(d.dot(side2), d.dot(side));
    if (std::abs(angle) < 20.0 * M_PI / 180.0 && d.dot(axis) < 0.85 * top) continue;
    Face nf{};
    for (int k = 0; k < 3; ++k) {
      int& l = local[static_cast<size_t>(f[static_cast<size_t>(k)])];
      if (l < 0) {
        l = tooth.crown.num_vertices();
        tooth.crown.positions.push_back(
            whole.crown.positions[static_cast<size_t>(f[static_cast<size_t>(k)])]);
        tooth.vertex_map.push_back(whole.vertex_map[static_cast<size_t>(f[static_cast<size_t>(k)])]);
      }
      nf[static_cast<size_t>(k)] = l;
    }
    tooth.crown.faces.push_back(nf);
  }
  const MeshTopology topo(tooth.crown);
  const auto loops = boundary_loops(tooth.crown, topo);
  ASSERT_EQ(loops.size(), 1u);
  for (int v : loops[0]) tooth.margin.push_back(tooth.vertex_map[static_cast<size_t>(v)]);
  ASSERT_GT(whole.crown.num_faces() - tooth.crown.num_faces(), 20);  // the wedge is more than a few faces
  double tip = 0;                                                    // the margin reaches up the wedge
  for (int v : loops[0])
    tip = std::max(tip, (tooth.crown.positions[static_cast<size_t>(v)] - base).dot(axis));
  EXPECT_GT(tip, 0.7 * top);

  const ToothSolid solid = close_tooth(tooth);
  expect_solid_keeps_crown(tooth, solid);
  EXPECT_TRUE(check_solid(solid.mesh).watertight()) << "cap " << solid.cap;
  fmt::print("wedged crown: {} of {} faces, margin tip at {:.2f} of the height, closed by cap {}\n",
             tooth.crown.num_faces(), whole.crown.num_faces(), tip / top, solid.cap);

  const double area = surface_area(tooth.crown);
  for (const double thickness : {0.5, 0.3, 0.1}) {
    SCOPED_TRACE(thickness);
    const ToothSolid shell = shell_solid(tooth, thickness);
    expect_solid_keeps_crown(tooth, shell);
    EXPECT_EQ(shell.cap, 5);
    const SolidCheck c = check_solid(shell.mesh);
    EXPECT_TRUE(c.watertight()) << "manifold " << c.manifold << " closed " << c.closed << " outward "
                                << c.outward << " self-intersections " << c.self_intersections;
    // A shell of a convex dome (radius ~3.8 mm) holds a little less than area x thickness.
    EXPECT_GT(c.volume, 0.8 * area * thickness);
    EXPECT_LT(c.volume, 1.01 * area * thickness);
    for (int v = 0; v < tooth.crown.num_vertices(); ++v) {
      const Vec3& p = shell.mesh.positions[static_cast<size_t>(shell.crown_vertices + v)];
      EXPECT_NEAR((p - tooth.crown.positions[static_cast<size_t>(v)]).norm(), thickness, 1e-9);
      EXPECT_LT((p - centre).norm(), (tooth.crown.positions[static_cast<size_t>(v)] - centre).norm() + 1e-9);
    }
  }
}

TEST(SolidCheck, DetectsOpenAndSelfIntersectingMeshes) {
  const Mesh sphere = test::icosphere(2);
  EXPECT_TRUE(check_solid(sphere).watertight());
  EXPECT_NEAR(check_solid(sphere).volume, enclosed_volume(sphere), 1e-9);
  Mesh open = sphere;
  open.faces.pop_back();
  EXPECT_FALSE(check_solid(open).closed);
  Mesh two = sphere;
  const Mesh other = test::icosphere(2, 1.0, Vec3(0.5, 0, 0));
  for (const Face& f : other.faces)
    two.faces.push_back(
        {f[0] + sphere.num_vertices(), f[1] + sphere.num_vertices(), f[2] + sphere.num_vertices()});
  two.positions.insert(two.positions.end(), other.positions.begin(), other.positions.end());
  const SolidCheck c = check_solid(two);
  EXPECT_TRUE(c.closed);
  EXPECT_GT(c.self_intersections, 0);
  EXPECT_FALSE(c.watertight());
}

}  // namespace
}  // namespace orthoset
