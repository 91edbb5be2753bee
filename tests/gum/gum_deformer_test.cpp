// GumDeformer: the morph, the border check, the local border release of an infeasible move, the relaxer.
#include "orthoset/gum/gum_deformer.hpp"

#include <algorithm>

#include "gum/morph_properties.hpp"
#include "orthoset/gum/morph_quality.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

// The synthetic arch's tooth 23 moved toward the border beside it (x = 32 mm, ~3.4 mm of gum away) by 0.5,
// 0.8, 0.95 and 1.2 of the band (test::border_band_case): at 0.5 and 0.8 the move is feasible and the whole
// scan border stays bit-exact; at 0.95 and 1.2 it is not (the morph and the relaxer alone fold the gum
// at 1.2: BorderFeasibility's test), and the deformer releases the border near 23 by min(1, (pass - 0.9) /
// 0.1): no flipped gum face, no gum self-intersection, the pass with the released border within the limit,
// and only border vertices within 6 mm of 23's margin moved, none farther than the tooth, the nearest ones
// most; the rest of the border stays bit-exact and the seam exact. The release fades in: at 0.95 half of it.
TEST(GumDeformer, ReleasesTheBorderNearTheToothOnlyWhereTheMoveIsInfeasible) {
  const test::SyntheticArch a = test::synthetic_arch();
  const test::BorderBandCase c = test::border_band_case(a.mesh, a.labels);
  const ArchParts& parts = c.parts;
  const size_t t = c.tooth;
  GumDeformer deformer(a.mesh, parts, c.weights);
  ASSERT_TRUE(deformer.morph().weights().has_release());
  std::vector<char> border(a.mesh.positions.size(), 0);
  for (const auto& loop : boundary_loops(a.mesh, MeshTopology(a.mesh)))
    for (int v : loop) border[static_cast<size_t>(v)] = 1;
  auto margin_distance = [&](size_t v) {
    double d = 1e9;
    for (int m : parts.teeth[t].margin)
      d = std::min(d, (a.mesh.positions[v] - a.mesh.positions[static_cast<size_t>(m)]).norm());
    return d;
  };
  std::vector<Vec3> out(a.mesh.positions.size());
  for (const double share : {0.5, 0.8, 0.95, 1.2}) {
    SCOPED_TRACE(share);
    std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
    motions[t].translation() = share * c.band;
    const GumUpdateResult r = deformer.update(motions, out);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(morph_quality(a.mesh, parts, out).flipped_faces, 0);
    EXPECT_EQ(test::gum_self_intersections(a.mesh, parts, out), 0);
    EXPECT_LT(test::seam_error(a.mesh, parts, motions, out), 1e-9);
    EXPECT_TRUE(r.feasible);
    EXPECT_EQ(r.fixed_border.feasible, share < 0.9);
    std::vector<char> released(out.size(), 0);
    if (share < 0.9) {
      EXPECT_TRUE(r.released.empty());
    } else {
      ASSERT_EQ(r.released.size(), 1u);
      const ReleasedBorder& b = r.released[0];
      EXPECT_EQ(b.tooth, static_cast<int>(t));
      EXPECT_GE(b.fixed.pass, share - 1e-9);
      EXPECT_NEAR(b.share, std::min(1.0, (b.fixed.pass - 0.9) / 0.1), 1e-12);
      if (share < 1.0) {
        EXPECT_LT(b.share, 0.6);
      }
      EXPECT_LE(b.released.pass, deformer.feasibility().limit());
      EXPECT_LT(b.released.pass, b.fixed.pass - 0.05);
      EXPECT_GT(b.border_vertices, 0);
      const double moved = share * c.band.norm();
      EXPECT_LE(b.max_shift, moved * 1.01);
      double near_shift = moved;  // the least shift of a released border vertex within 1 mm of the margin
      for (int v : deformer.released_border(b.tooth)) {
        const auto vi = static_cast<size_t>(v);
        released[vi] = 1;
        EXPECT_TRUE(border[vi]);
        EXPECT_LT(margin_distance(vi), 6.0 + 1e-9);
        if (margin_distance(vi) < 1.0)
          near_shift = std::min(near_shift, (out[vi] - a.mesh.positions[vi]).norm());
      }
      if (share > 1.0) {
        EXPECT_GT(near_shift, 0.8 * moved);
      }
    }
    int fixed_moved = 0;
    for (size_t v = 0; v < out.size(); ++v)
      fixed_moved += border[v] && !released[v] && out[v] != a.mesh.positions[v];
    EXPECT_EQ(fixed_moved, 0);
  }
}

// Without a release (RbfMorphOptions::border_release_distance = 0) an infeasible move stays as the morph left
// it: reported, not relaxed, the whole border bit-exact.
TEST(GumDeformer, WithoutAReleaseAnInfeasibleMoveIsOnlyReported) {
  const test::SyntheticArch a = test::synthetic_arch();
  const test::BorderBandCase c = test::border_band_case(a.mesh, a.labels);
  RbfMorphOptions o;
  o.border_release_distance = 0.0;
  GumDeformer deformer(a.mesh, c.parts, rbf_gum_weights(a.mesh, c.parts, o));
  EXPECT_FALSE(deformer.morph().weights().has_release());
  std::vector<Eigen::Isometry3d> motions(c.parts.teeth.size(), Eigen::Isometry3d::Identity());
  motions[c.tooth].translation() = 1.2 * c.band;
  std::vector<Vec3> out(a.mesh.positions.size()), morphed(a.mesh.positions.size());
  const GumUpdateResult r = deformer.update(motions, out);
  ASSERT_TRUE(deformer.morph().apply(motions, morphed));
  EXPECT_FALSE(r.fixed_border.feasible);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.released.empty());
  EXPECT_EQ(r.relax.checked_faces, 0);
  EXPECT_EQ(out, morphed);
  const std::vector<Eigen::Isometry3d> wrong(1, Eigen::Isometry3d::Identity());
  EXPECT_FALSE(deformer.update(wrong, out).ok);
  GumDeformerOptions bad;
  bad.release_ramp = -1.0;
  EXPECT_THROW(GumDeformer(a.mesh, c.parts, c.weights, bad), InvalidInput);
}

}  // namespace
}  // namespace orthoset
