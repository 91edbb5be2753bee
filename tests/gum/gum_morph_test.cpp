#include "orthoset/gum/gum_morph.hpp"

#include "gum/morph_properties.hpp"
#include "orthoset/gum/harmonic_morph.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

struct Fixture {
  test::SyntheticArch a = test::synthetic_arch();
  ArchParts parts = extract_parts(a.mesh, a.labels);
  ArchFrames frames = tooth_frames(a.mesh, parts);
};

TEST(GumMorph, IdentityMotionsGiveTheRestArch) {
  const Fixture f;
  for (int method = 0; method < 2; ++method) {
    const GumMorph morph(
        f.a.mesh, f.parts,
        method == 0 ? rbf_gum_weights(f.a.mesh, f.parts) : harmonic_gum_weights(f.a.mesh, f.parts));
    std::vector<Vec3> out(f.a.mesh.positions.size());
    const std::vector<Eigen::Isometry3d> id(f.parts.teeth.size(), Eigen::Isometry3d::Identity());
    ASSERT_TRUE(morph.apply(id, out));
    for (size_t v = 0; v < out.size(); ++v) EXPECT_LT((out[v] - f.a.mesh.positions[v]).norm(), 1e-9);
  }
}

TEST(GumMorph, SeamStaysClosedAndBorderAndFarGumStayPut) {
  const Fixture f;
  const MeshTopology topo(f.a.mesh);
  const GumMorph morph(f.a.mesh, f.parts, harmonic_gum_weights(f.a.mesh, f.parts));
  std::vector<Eigen::Isometry3d> motions;
  for (const auto& fr : f.frames.teeth) motions.push_back(test::to_motion(fr, {"", {0, 2, 1}, {10, 5, 0}}));
  std::vector<Vec3> out(f.a.mesh.positions.size());
  ASSERT_TRUE(morph.apply(motions, out));
  EXPECT_LT(test::seam_error(f.a.mesh, f.parts, motions, out), 1e-9);
  std::vector<bool> is_free(out.size(), false);
  for (int v : morph.weights().vertex) is_free[static_cast<size_t>(v)] = true;
  for (size_t v = 0; v < out.size(); ++v) {
    if (f.parts.vertex_tooth[v] >= 0 || is_free[v]) continue;
    EXPECT_EQ(out[v], f.a.mesh.positions[v]);  // fixed gum: bit-exact
  }
  for (int v = 0; v < topo.num_vertices(); ++v) {
    if (topo.is_boundary_vertex(v)) {
      EXPECT_FALSE(is_free[static_cast<size_t>(v)]);
    }
  }
}

TEST(GumMorph, RejectsMismatchedSizesWithoutThrowingInTheHotPath) {
  const Fixture f;
  const GumMorph morph(f.a.mesh, f.parts, rbf_gum_weights(f.a.mesh, f.parts));
  std::vector<Vec3> out(3);
  const std::vector<Eigen::Isometry3d> id(f.parts.teeth.size(), Eigen::Isometry3d::Identity());
  EXPECT_FALSE(morph.apply(id, out));
  std::vector<Vec3> full(f.a.mesh.positions.size());
  EXPECT_FALSE(morph.apply(std::vector<Eigen::Isometry3d>(2), full));
  GumWeights bad = rbf_gum_weights(f.a.mesh, f.parts);
  bad.offsets.pop_back();
  EXPECT_THROW(GumMorph(f.a.mesh, f.parts, bad), InvalidInput);
}

TEST(GumMorph, GatherWeightsDropsNegligibleEntries) {
  const GumWeights w = gather_weights(Vec3::Zero(), {0, 1}, 3, 1e-3, [](size_t i, double* g) {
    g[4 * 0 + 3] = i == 0 ? 1.0 : 1e-9;  // tooth 0: kept for vertex 0 only
    g[4 * 2 + 0] = 0.5;                  // tooth 2: kept for both
  });
  ASSERT_EQ(w.offsets, (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(w.tooth, (std::vector<int>{0, 2, 2}));
  EXPECT_FLOAT_EQ(w.g[1][0], 0.5f);
}

}  // namespace
}  // namespace orthoset
