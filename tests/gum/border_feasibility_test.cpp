// BorderFeasibility: a move is infeasible with the border fixed when a margin passes (nearly) a border point.
#include "orthoset/gum/border_feasibility.hpp"

#include "gum/morph_properties.hpp"
#include "orthoset/gum/fold_relax.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/mesh/error.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

// The synthetic arch's last tooth (23, centred at x = 25 mm) has the border x = 32 mm beside it, about 3.4 mm
// of gum away (the gum also falls toward the border). Moving 23 by s e, e = b - m for the pair (margin point
// m, border point b) that a move toward the border presses hardest, passes that pair by exactly s (and no
// pair by much more). So s = 0.5 and 0.8 are feasible, 1.2 is not, and the report names the tooth, the band
// and the advance; a move along the border (+y) is feasible. The morph (RBF + FoldRelaxer) agrees: no flipped
// gum face at 0.5 and 0.8, folds at 1.2 (the margin then lies beyond the fixed border: no surface with both
// avoids a fold).
TEST(BorderFeasibility, AMarginThatPassesTheFixedBorderIsInfeasible) {
  const test::SyntheticArch a = test::synthetic_arch();
  const test::BorderBandCase c = test::border_band_case(a.mesh, a.labels);
  const ArchParts& parts = c.parts;
  const size_t t = c.tooth;
  const GumMorph morph(a.mesh, parts, c.weights);
  const BorderFeasibility feasibility(a.mesh, parts, morph.weights());
  FoldRelaxer relaxer(a.mesh, parts, morph.weights());
  ASSERT_GE(c.pair.border_vertex, 0);
  const Vec3 e = c.band;
  EXPECT_NEAR(a.mesh.positions[static_cast<size_t>(c.pair.border_vertex)].x(), 32.0, 1e-9);
  EXPECT_GT(e.norm(), 2.5);
  EXPECT_LT(e.norm(), 4.0);
  std::vector<Vec3> out(a.mesh.positions.size());
  for (const double share : {0.5, 0.8, 1.2}) {
    SCOPED_TRACE(share);
    std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
    motions[t].translation() = share * e;
    const MoveFeasibility f = feasibility.check(motions);
    EXPECT_GE(f.worst.pass, share - 1e-9);
    EXPECT_LT(f.worst.pass, share * 1.1);
    EXPECT_EQ(f.feasible, share < 0.9);
    EXPECT_EQ(f.worst.tooth, static_cast<int>(t));
    EXPECT_NEAR(f.worst.toward / f.worst.band, f.worst.pass, 1e-9);
    EXPECT_LE(f.worst.band, e.norm() + 1e-9);
    ASSERT_TRUE(morph.apply(motions, out));
    relaxer.relax(motions, out);
    const int flips = morph_quality(a.mesh, parts, out).flipped_faces;
    if (f.feasible) {
      EXPECT_EQ(flips, 0);
    } else {
      EXPECT_GT(flips, 0);
    }
  }
  std::vector<Eigen::Isometry3d> along(parts.teeth.size(), Eigen::Isometry3d::Identity());
  along[t].translation() = Vec3(0, 3, 0);
  EXPECT_TRUE(feasibility.check(along).feasible);
  EXPECT_LT(feasibility.check(along).worst.pass, 0.6);
  // Nothing moved: feasible, no tooth named.
  const std::vector<Eigen::Isometry3d> still(parts.teeth.size(), Eigen::Isometry3d::Identity());
  EXPECT_TRUE(feasibility.check(still).feasible);
  EXPECT_EQ(feasibility.check(still).worst.tooth, -1);
}

TEST(BorderFeasibility, RejectsBadOptions) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const GumWeights w = rbf_gum_weights(a.mesh, parts);
  BorderFeasibilityOptions o;
  o.min_band_share = 1.0;
  EXPECT_THROW(BorderFeasibility(a.mesh, parts, w, o), InvalidInput);
  o = {};
  o.reach = 0.0;
  EXPECT_THROW(BorderFeasibility(a.mesh, parts, w, o), InvalidInput);
}

}  // namespace
}  // namespace orthoset
