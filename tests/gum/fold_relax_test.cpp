// FoldRelaxer: folded gum faces are unfolded locally; teeth and border never move.
#include "orthoset/gum/fold_relax.hpp"

#include "gum/morph_properties.hpp"
#include "orthoset/gum/border_feasibility.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

// The synthetic arch's tooth 23 moved toward the border beside it (x = 32 mm) by 0.8 of the gum band between
// them (the RBF on the cut as is): the morph folds a few gum faces by the border, the relaxer unfolds them
// with no gum self-intersection, moves only free gum vertices off the border near the fold, and leaves every
// tooth and border vertex bit-exactly where the morph put it. At 0.5 of the band nothing folds and the
// relaxer changes nothing. With no motion it checks no face.
TEST(FoldRelaxer, UnfoldsTheGumByTheBorderAndKeepsTheTeethAndTheBorder) {
  const test::SyntheticArch a = test::synthetic_arch();
  const test::BorderBandCase c = test::border_band_case(a.mesh, a.labels);
  const ArchParts& parts = c.parts;
  const size_t t = c.tooth;
  const BorderPass& worst = c.pair;
  const Vec3 e = c.band;
  const GumMorph morph(a.mesh, parts, c.weights);
  FoldRelaxer relaxer(a.mesh, parts, morph.weights());
  EXPECT_GT(relaxer.num_watched_faces(), 0);
  std::vector<char> is_free(a.mesh.positions.size(), 0), border(a.mesh.positions.size(), 0);
  for (int v : morph.weights().vertex) is_free[static_cast<size_t>(v)] = 1;
  for (const auto& loop : boundary_loops(a.mesh, MeshTopology(a.mesh)))
    for (int v : loop) border[static_cast<size_t>(v)] = 1;
  std::vector<Vec3> out(a.mesh.positions.size());
  for (const double share : {0.5, 0.8}) {
    SCOPED_TRACE(share);
    std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
    motions[t].translation() = share * e;
    ASSERT_TRUE(morph.apply(motions, out));
    const std::vector<Vec3> morphed = out;
    const int flips = morph_quality(a.mesh, parts, out).flipped_faces;
    const FoldRelaxResult r = relaxer.relax(motions, out);
    EXPECT_GT(r.checked_faces, 0);
    EXPECT_EQ(r.flipped_before, flips);  // every flipped face was checked
    EXPECT_EQ(r.flipped_after, 0);
    EXPECT_EQ(morph_quality(a.mesh, parts, out).flipped_faces, 0);
    EXPECT_EQ(test::gum_self_intersections(a.mesh, parts, out), 0);
    if (share < 0.6) {
      EXPECT_EQ(flips, 0);
      EXPECT_EQ(out, morphed);
      continue;
    }
    EXPECT_GT(flips, 0);
    EXPECT_GT(r.relaxed_vertices, 0);
    int changed = 0;
    for (size_t v = 0; v < out.size(); ++v) {
      if (out[v] == morphed[v]) continue;
      ++changed;
      EXPECT_TRUE(is_free[v] && !border[v] && parts.vertex_tooth[v] < 0) << v;
      EXPECT_LT((a.mesh.positions[v] - a.mesh.positions[static_cast<size_t>(worst.border_vertex)]).norm(),
                8.0)
          << v;
    }
    EXPECT_GT(changed, 0);
    EXPECT_LE(changed, r.relaxed_vertices);
    EXPECT_LT(test::seam_error(a.mesh, parts, motions, out), 1e-12);
  }
  const std::vector<Eigen::Isometry3d> still(parts.teeth.size(), Eigen::Isometry3d::Identity());
  EXPECT_EQ(relaxer.faces_to_check(still), 0u);
}

TEST(FoldRelaxer, RejectsBadOptions) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const GumWeights w = rbf_gum_weights(a.mesh, parts);
  FoldRelaxOptions o;
  o.iterations = 0;
  EXPECT_THROW(FoldRelaxer(a.mesh, parts, w, o), InvalidInput);
  FoldRelaxOptions bound;
  bound.max_untangle_vertices = -1;
  EXPECT_THROW(FoldRelaxer(a.mesh, parts, w, bound), InvalidInput);
  // untangle()'s line search (round 11)
  for (int k = 0; k < 4; ++k) {
    FoldRelaxOptions u;
    if (k == 0) u.untangle_passes = -1;
    if (k == 1) u.untangle_projections = -1;
    if (k == 2) u.separation_gap = -0.01;
    if (k == 3) u.max_untangle_updates = -1;
    EXPECT_THROW(FoldRelaxer(a.mesh, parts, w, u), InvalidInput) << k;
  }
}

}  // namespace
}  // namespace orthoset
