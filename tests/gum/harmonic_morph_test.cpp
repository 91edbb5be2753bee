// GCC's -Wnull-dereference fires inside Eigen's inlined assignment code here (a false positive).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wnull-dereference"
#endif
#include "orthoset/gum/harmonic_morph.hpp"

#include "gum/morph_properties.hpp"
#include "orthoset/mesh/error.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

TEST(HarmonicMorph, HarmonicWeightsObeyTheMaximumPrinciple) {
  // All teeth translated by the same t: every free gum vertex moves by s t with 0 <= s <= 1.
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  HarmonicMorphOptions o;
  o.order = 1;
  const GumMorph morph(a.mesh, parts, harmonic_gum_weights(a.mesh, parts, o));
  std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
  const Vec3 t(0.3, -0.4, 1.2);
  for (auto& m : motions) m.translation() = t;
  std::vector<Vec3> out(a.mesh.positions.size());
  ASSERT_TRUE(morph.apply(motions, out));
  for (int v : morph.weights().vertex) {
    const Vec3 d = out[static_cast<size_t>(v)] - a.mesh.positions[static_cast<size_t>(v)];
    const double s = d.dot(t) / t.squaredNorm();
    EXPECT_GE(s, -1e-6);
    EXPECT_LE(s, 1.0 + 1e-6);
    EXPECT_LT((d - s * t).norm(), 1e-5);
  }
}

TEST(HarmonicMorph, BiharmonicLeavesTheCrownTangentially) {
  // Extrude one tooth: the first gum ring follows more closely with order 2 (slope continuity) than
  // with order 1.
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
  motions[0].translation() = Vec3(0, 0, 1);
  double ring[2] = {0, 0};
  for (int order = 1; order <= 2; ++order) {
    HarmonicMorphOptions o;
    o.order = order;
    const GumMorph morph(a.mesh, parts, harmonic_gum_weights(a.mesh, parts, o));
    std::vector<Vec3> out(a.mesh.positions.size());
    ASSERT_TRUE(morph.apply(motions, out));
    int n = 0;
    for (size_t v = 0; v < out.size(); ++v) {
      if (parts.vertex_tooth[v] >= 0) continue;
      double nearest = 1e9;
      for (int m : parts.teeth[0].margin)
        nearest = std::min(nearest, (a.mesh.positions[v] - a.mesh.positions[static_cast<size_t>(m)]).norm());
      if (nearest < 0.45) {
        ring[order - 1] += out[v].z() - a.mesh.positions[v].z();
        ++n;
      }
    }
    ASSERT_GT(n, 0);
    ring[order - 1] /= n;
  }
  EXPECT_GT(ring[1], ring[0]);
}

TEST(HarmonicMorph, BadOptionsAreRejected) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  HarmonicMorphOptions o;
  o.order = 3;
  EXPECT_THROW(harmonic_gum_weights(a.mesh, parts, o), InvalidInput);
  o.order = 2;
  o.fixed_distance = -1;
  EXPECT_THROW(harmonic_gum_weights(a.mesh, parts, o), InvalidInput);
}

}  // namespace
}  // namespace orthoset
