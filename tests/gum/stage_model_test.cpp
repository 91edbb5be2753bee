#include "orthoset/gum/stage_model.hpp"

#include <fmt/core.h>

#include "gum/morph_properties.hpp"
#include "orthoset/gum/harmonic_morph.hpp"
#include "orthoset/gum/papilla.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/gum/untangle.hpp"
#include "orthoset/mesh/error.hpp"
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

// Real scans, the pipeline of `orthoset deform`: the scan's own gum self-intersections relaxed away
// (untangle.hpp), papillae widened to 2 mm, RBF morph, flat base. t3ds-013H18FF-upper (5 gum-gum
// intersections in the scan, border simple seen from above): the stage model is a watertight solid at
// rest and with a central incisor moved 1 mm labially and tipped 5°. The other clean scans have borders
// that fold under themselves seen along the occlusal axis (undercuts at the cut edge): the border region
// is first moved sideways onto a simple outline (prepare_border_for_base), which takes their based models
// from 91, 211, 51 intersecting pairs to 7, 12, 24 (base walls against gum that overhangs further in;
// docs/gum.md), so for them closed + manifold, at most 24 pairs and "the moved incisor adds no
// intersection" are asserted.
TEST(StageModel, RealScansWithAMovedIncisorAreWatertightSolids) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : test::clean_scan_ids()) {
    SCOPED_TRACE(id);
    test::Scan s = test::load_scan(id);
    const ArchParts parts = widen_papillae(s.mesh, extract_parts(s.mesh, s.labels), 2.0);
    const UntangleResult untangled = untangle_gum(s.mesh, parts);
    EXPECT_EQ(untangled.intersections_after, 0);
    EXPECT_LT(untangled.max_displacement, 1.0);
    const ArchFrames frames = tooth_frames(s.mesh, parts);
    const BorderPreparation border = prepare_border_for_base(s.mesh, parts, frames.occlusal);
    EXPECT_LT(border.max_displacement, 2.0);
    const BasePlane plane = base_plane(s.mesh, parts, frames.occlusal);
    const SolidCheck rest = check_solid(assemble_stage_model(s.mesh, s.mesh.positions, plane));
    const bool strict = id == "t3ds-013H18FF-upper";
    if (strict) {
      EXPECT_EQ(untangled.intersections_before, 5);
      ASSERT_TRUE(rest.watertight()) << "rest arch with base: " << describe(rest);
    }
    EXPECT_TRUE(rest.manifold && rest.closed && rest.outward) << describe(rest);
    EXPECT_LE(rest.self_intersections, 24) << describe(rest);  // measured 7, 12, 24 (91, 211, 51 before)
    const GumMorph morph(s.mesh, parts, rbf_gum_weights(s.mesh, parts));
    // A central incisor moved 1 mm labially and tipped 5°: a realistic part of a set-up.
    std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
    size_t t = 0;
    while (t < parts.teeth.size() && parts.teeth[t].fdi % 10 != 1) ++t;
    ASSERT_LT(t, parts.teeth.size());
    motions[t] = test::to_motion(frames.teeth[t], {"", {0, 1.0, 0}, {0, 5, 0}});
    std::vector<Vec3> moved(s.mesh.positions.size());
    ASSERT_TRUE(morph.apply(motions, moved));
    const SolidCheck c = check_solid(assemble_stage_model(s.mesh, moved, plane));
    if (strict) {
      EXPECT_TRUE(c.watertight()) << describe(c);
    }
    EXPECT_TRUE(c.manifold && c.closed && c.outward) << describe(c);
    EXPECT_LE(c.self_intersections, rest.self_intersections) << describe(c);
  }
}

}  // namespace
}  // namespace orthoset
