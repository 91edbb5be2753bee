#include "orthoset/gum/stage_model.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "gum/morph_properties.hpp"
#include "orthoset/gum/blend_anchors.hpp"
#include "orthoset/gum/harmonic_morph.hpp"
#include "orthoset/gum/papilla.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/gum/untangle.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

std::string describe(const SolidCheck& c) {
  return fmt::format("manifold {} closed {} outward {} self-intersections {}", c.manifold, c.closed,
                     c.outward, c.self_intersections);
}

TEST(StageModel, SyntheticArchWithMovedTeethIsOneWatertightSolid) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const ArchFrames frames = tooth_frames(a.mesh, parts);
  const BasePlane plane = base_plane(a.mesh, parts, frames.occlusal);
  const GumMorph morph(a.mesh, parts, harmonic_gum_weights(a.mesh, parts));
  std::vector<Eigen::Isometry3d> motions;
  for (size_t t = 0; t < parts.teeth.size(); ++t) {
    motions.push_back(test::to_motion(frames.teeth[t], {"", {0, t % 2 ? 2.0 : -2.0, 1.0}, {10, 0, 5}}));
  }
  std::vector<Vec3> moved(a.mesh.positions.size());
  ASSERT_TRUE(morph.apply(motions, moved));
  const Mesh stage = assemble_stage_model(a.mesh, moved, plane);
  const SolidCheck c = check_solid(stage);
  EXPECT_TRUE(c.watertight()) << describe(c);
  // Without a base the open scan stays open but is still manifold and free of self-intersections.
  const SolidCheck open = check_solid(assemble_stage_model(a.mesh, moved, std::nullopt));
  EXPECT_TRUE(open.manifold);
  EXPECT_FALSE(open.closed);
  EXPECT_EQ(open.self_intersections, 0);
  EXPECT_THROW(assemble_stage_model(a.mesh, std::vector<Vec3>(3), plane), InvalidInput);
}

// Real scans, the pipeline of `orthoset deform --base`: the scan's own gum self-intersections relaxed
// away (untangle.hpp), the default gum set-up (papillae widened by 3.5 mm, RBF morph with blend anchors),
// flat base trimmed along its trim surface (its plane from the cut as is, as `orthoset deform` does: the
// occlusal axis of the widened margins differs a little, and with it iosseg-039-upper's rest model had 10
// intersecting pairs between wall and gum).
// Three of the four clean scans have borders that fold under themselves seen along the occlusal axis
// (undercuts at the cut edge; walls extruded from the border itself crossed the gum: 7, 12 and 24
// intersecting pairs even after moving the border region sideways). The stage model must be a
// watertight solid (CGAL: closed, manifold, outward, no self-intersection) at rest and with a central
// incisor moved 1 mm labially and tipped 5°, and the trim never touches a crown.
TEST(StageModel, RealScansWithAMovedIncisorAreWatertightSolids) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : test::clean_scan_ids()) {
    SCOPED_TRACE(id);
    test::Scan s = test::load_scan(id);
    const ArchParts cut = extract_parts(s.mesh, s.labels);
    const ArchParts parts = widen_papillae(s.mesh, cut, 3.5);
    const UntangleResult untangled = untangle_gum(s.mesh, parts);
    EXPECT_EQ(untangled.intersections_after, 0);
    EXPECT_LT(untangled.max_displacement, 1.0);
    if (id == "t3ds-013H18FF-upper") {
      EXPECT_EQ(untangled.intersections_before, 5);
    }
    const ArchFrames frames = tooth_frames(s.mesh, parts);
    const BasePlane plane = base_plane(s.mesh, cut, tooth_frames(s.mesh, cut).occlusal);
    const SolidCheck rest = check_solid(assemble_stage_model(s.mesh, s.mesh.positions, plane));
    EXPECT_TRUE(rest.watertight()) << "rest arch with base: " << describe(rest);
    RbfMorphOptions o;
    o.blend_anchors = gum_blend_anchors(s.mesh, cut, parts);
    const GumMorph morph(s.mesh, parts, rbf_gum_weights(s.mesh, parts, o));
    // A central incisor moved 1 mm labially and tipped 5°: a realistic part of a set-up.
    std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
    size_t t = 0;
    while (t < parts.teeth.size() && parts.teeth[t].fdi % 10 != 1) ++t;
    ASSERT_LT(t, parts.teeth.size());
    motions[t] = test::to_motion(frames.teeth[t], {"", {0, 1.0, 0}, {0, 5, 0}});
    std::vector<Vec3> moved(s.mesh.positions.size());
    ASSERT_TRUE(morph.apply(motions, moved));
    const SolidCheck c = check_solid(assemble_stage_model(s.mesh, moved, plane));
    EXPECT_TRUE(c.watertight()) << describe(c);
  }
}

// The based rest model of more real scans (every 4th labelled scan that is one manifold piece, that the
// extraction cuts cleanly and whose own surface is free of self-intersections once untangled), and the
// stage with every tooth moved 0.5 mm buccally and tipped 2° (about two aligner steps): a watertight
// solid each time, whatever its border looks like.
TEST(StageModel, BasedModelsOfASampleOfRealScansAreWatertightSolids) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  std::vector<std::string> ids;
  for (const auto& e : std::filesystem::directory_iterator(test::scans_dir())) {
    if (e.path().extension() == ".ply") ids.push_back(e.path().stem().string());
  }
  std::sort(ids.begin(), ids.end());
  int checked = 0, staged_watertight = 0;
  for (size_t k = 0; k < ids.size(); k += 4) {
    SCOPED_TRACE(ids[k]);
    test::Scan s = test::load_scan(ids[k]);
    const ManifoldReport input = manifold_report(s.mesh);
    if (!input.is_manifold() || input.components != 1) continue;  // repair first (orthoset repair)
    ArchParts cut, parts;
    try {
      cut = extract_parts(s.mesh, s.labels);
      parts = widen_papillae(s.mesh, cut, 3.5);
    } catch (const TopologyError&) {
      continue;  // refused by the extraction (handles, holes in a crown): not a stage-model case
    }
    if (untangle_gum(s.mesh, parts).intersections_after > 0) continue;
    if (!self_intersecting_faces(s.mesh).empty()) continue;  // intersections inside a crown: scan defect
    const ArchFrames frames = tooth_frames(s.mesh, parts);
    BasePlane plane;
    try {
      plane = base_plane(s.mesh, cut, tooth_frames(s.mesh, cut).occlusal);
    } catch (const TopologyError&) {
      continue;  // a closed scan needs no base
    }
    FlatBase b;
    try {
      b = add_flat_base(assemble_stage_model(s.mesh, s.mesh.positions, std::nullopt), plane);
    } catch (const TopologyError& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    const SolidCheck c = check_solid(b.mesh);
    EXPECT_TRUE(c.watertight()) << describe(c);
    // A set-up stage: every tooth moved 0.5 mm buccally and tipped 2° (the default gum set-up): still one
    // solid.
    RbfMorphOptions o;
    o.blend_anchors = gum_blend_anchors(s.mesh, cut, parts);
    const GumMorph morph(s.mesh, parts, rbf_gum_weights(s.mesh, parts, o));
    std::vector<Eigen::Isometry3d> motions;
    for (const ToothFrame& f : frames.teeth)
      motions.push_back(test::to_motion(f, {"", {0, 0.5, 0}, {0, 2, 0}}));
    std::vector<Vec3> moved(s.mesh.positions.size());
    ASSERT_TRUE(morph.apply(motions, moved));
    const SolidCheck staged = check_solid(assemble_stage_model(s.mesh, moved, plane));
    // The base adds nothing: intersections of the moved open surface itself (crowns meeting, folded
    // gum: the morph's and the plan's business) are all the based model may have.
    const size_t open_pairs =
        self_intersecting_faces(assemble_stage_model(s.mesh, moved, std::nullopt)).size();
    EXPECT_TRUE(staged.manifold && staged.closed && staged.outward) << describe(staged);
    EXPECT_EQ(static_cast<size_t>(staged.self_intersections), open_pairs) << describe(staged);
    staged_watertight += staged.watertight();
    fmt::print(
        "{}: {} loops, {} faces trimmed, {} dropped, snap {:.3f} mm, crown clearance {:.2f} mm, rest {}, all "
        "teeth "
        "moved {} ({} pairs without base)\n",
        ids[k], b.loops, b.trimmed_faces, b.dropped_faces, b.max_snap, plane.min_crown_clearance, describe(c),
        describe(staged), open_pairs);
    ++checked;
  }
  EXPECT_GE(checked, 12);  // 14 of the 40 sampled scans qualify
  EXPECT_EQ(staged_watertight, checked);
}

}  // namespace
}  // namespace orthoset
