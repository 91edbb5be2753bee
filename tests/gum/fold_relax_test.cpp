// FoldRelaxer: folded gum faces near a fixed border are unfolded locally; teeth and border never move.
#include "orthoset/gum/fold_relax.hpp"

#include "gum/morph_properties.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

// A gum vertex 2 mm from the border pushed 1.5 mm (about three grid steps) through its neighbours folds its
// faces; the relaxer unfolds them, moves only free gum vertices near it, and leaves every tooth and border
// vertex bit-exactly where it was. A surface without a fold is left bit-exactly as it is.
TEST(FoldRelaxer, UnfoldsAPushedVertexAndKeepsTheTeethAndTheBorder) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const GumWeights w = rbf_gum_weights(a.mesh, parts);
  FoldRelaxer relaxer(a.mesh, parts, w);
  EXPECT_GT(relaxer.num_watched_faces(), 0);
  std::vector<Vec3> moved = a.mesh.positions;
  EXPECT_EQ(relaxer.relax(moved).flipped_before, 0);
  EXPECT_EQ(moved, a.mesh.positions);
  // The free gum vertex nearest (29.6, -13, z): beside tooth 23, 2.4 mm inside the border x = 32.
  std::vector<char> is_free(moved.size(), 0);
  for (int v : w.vertex) is_free[static_cast<size_t>(v)] = 1;
  size_t pushed = 0;
  double best = 1e9;
  for (size_t v = 0; v < moved.size(); ++v) {
    const double d = (moved[v].head<2>() - Eigen::Vector2d(29.6, -13.0)).norm();
    if (is_free[v] && d < best) best = d, pushed = v;
  }
  ASSERT_LT(best, 0.3);
  moved[pushed].x() += 1.5;
  ASSERT_GT(morph_quality(a.mesh, parts, moved).flipped_faces, 0);
  const std::vector<Vec3> folded = moved;
  const FoldRelaxResult r = relaxer.relax(moved);
  EXPECT_GT(r.flipped_before, 0);
  EXPECT_EQ(r.flipped_after, 0);
  EXPECT_GT(r.relaxed_vertices, 0);
  EXPECT_EQ(morph_quality(a.mesh, parts, moved).flipped_faces, 0);
  EXPECT_EQ(test::gum_self_intersections(a.mesh, parts, moved), 0);
  std::vector<char> border(moved.size(), 0);
  for (const auto& loop : boundary_loops(a.mesh, MeshTopology(a.mesh)))
    for (int v : loop) border[static_cast<size_t>(v)] = 1;
  int changed = 0;
  for (size_t v = 0; v < moved.size(); ++v) {
    if (moved[v] == folded[v]) continue;
    ++changed;
    EXPECT_TRUE(is_free[v] && !border[v] && parts.vertex_tooth[v] < 0) << v;
    EXPECT_LT((folded[v] - folded[pushed]).norm(), 5.0) << v;  // local
  }
  EXPECT_EQ(changed, r.relaxed_vertices);
}

}  // namespace
}  // namespace orthoset
