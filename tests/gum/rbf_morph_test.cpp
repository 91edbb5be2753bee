// GCC's -Wnull-dereference fires inside Eigen's inlined assignment code here (a false positive).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wnull-dereference"
#endif
#include "orthoset/gum/rbf_morph.hpp"

#include "gum/morph_properties.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

TEST(RbfMorph, WendlandKernelsArePositiveDecreasingAndCompact) {
  for (RbfKernel k : {RbfKernel::kWendlandC2, RbfKernel::kWendlandC4}) {
    EXPECT_DOUBLE_EQ(rbf_kernel(k, 0.0, 5.0), 1.0);
    EXPECT_EQ(rbf_kernel(k, 5.0, 5.0), 0.0);
    EXPECT_EQ(rbf_kernel(k, 7.0, 5.0), 0.0);
    double last = 1.0;
    for (double r = 0.1; r < 5.0; r += 0.1) {
      const double v = rbf_kernel(k, r, 5.0);
      EXPECT_GT(v, 0.0);
      EXPECT_LT(v, last);
      last = v;
    }
  }
}

TEST(RbfMorph, GumBeyondTheSupportDoesNotMove) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  RbfMorphOptions o;
  o.support_radius = 5.0;
  const GumMorph morph(a.mesh, parts, rbf_gum_weights(a.mesh, parts, o));
  std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
  motions[0].translation() = Vec3(0, 2, 0);  // tooth 11
  std::vector<Vec3> out(a.mesh.positions.size());
  ASSERT_TRUE(morph.apply(motions, out));
  // Beyond the support of every anchor (margin anchors of all teeth, and border anchors, which lie within
  // the support of a margin anchor): farther than twice the support from every margin.
  int checked = 0;
  for (size_t v = 0; v < out.size(); ++v) {
    double nearest = 1e9;
    for (const auto& tooth : parts.teeth) {
      for (int m : tooth.margin)
        nearest = std::min(nearest, (a.mesh.positions[v] - a.mesh.positions[static_cast<size_t>(m)]).norm());
    }
    if (nearest > 10.0 + 1e-9) {
      EXPECT_EQ(out[v], a.mesh.positions[v]);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(RbfMorph, InterpolatesTheAnchorsNextToTheMargin) {
  // Gum one grid step from a translated tooth's margin moves almost with it (anchors 0.4 mm apart).
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const GumMorph morph(a.mesh, parts, rbf_gum_weights(a.mesh, parts));
  std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
  motions[0].translation() = Vec3(0, 0, 1);
  std::vector<Vec3> out(a.mesh.positions.size());
  ASSERT_TRUE(morph.apply(motions, out));
  int checked = 0;
  for (size_t v = 0; v < out.size(); ++v) {
    if (parts.vertex_tooth[v] >= 0) continue;
    double nearest = 1e9;
    for (int m : parts.teeth[0].margin)
      nearest = std::min(nearest, (a.mesh.positions[v] - a.mesh.positions[static_cast<size_t>(m)]).norm());
    if (nearest < 0.45) {  // the first gum ring (grid step 0.4 mm)
      EXPECT_GT(out[v].z() - a.mesh.positions[v].z(), 0.7);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

// The scan border stays fixed by default (issue 6); with border_follow_distance D the border within D of a
// moved tooth's margin follows it in part (at most as far as the tooth moves), the border farther than D from
// every margin stays bit-exactly in place, and the gum does not fold.
TEST(RbfMorph, BorderIsFixedOrFollowsANearbyToothWhenAsked) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const MeshTopology topo(a.mesh);
  auto margin_distance = [&](size_t v, const ToothPart& tooth) {
    double d = 1e9;
    for (int m : tooth.margin)
      d = std::min(d, (a.mesh.positions[v] - a.mesh.positions[static_cast<size_t>(m)]).norm());
    return d;
  };
  std::vector<size_t> border;
  double nearest = 1e9;  // border to the margin of tooth 11 (index 0)
  for (size_t v = 0; v < a.mesh.positions.size(); ++v) {
    if (!topo.is_boundary_vertex(static_cast<int>(v))) continue;
    border.push_back(v);
    nearest = std::min(nearest, margin_distance(v, parts.teeth[0]));
  }
  ASSERT_FALSE(border.empty());
  std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
  motions[0].translation() = Vec3(0, 2, 0);
  std::vector<Vec3> out(a.mesh.positions.size());
  for (const double follow : {0.0, nearest + 3.0}) {
    SCOPED_TRACE(follow);
    RbfMorphOptions o;
    o.border_follow_distance = follow;
    const GumMorph morph(a.mesh, parts, rbf_gum_weights(a.mesh, parts, o));
    ASSERT_TRUE(morph.apply(motions, out));
    int fixed = 0, followed = 0;
    for (size_t v : border) {
      double d = 1e9;
      for (const ToothPart& tooth : parts.teeth) d = std::min(d, margin_distance(v, tooth));
      const double moved = (out[v] - a.mesh.positions[v]).norm();
      EXPECT_LE(moved, 2.0 + 1e-6);
      if (d >= follow) {
        EXPECT_EQ(out[v], a.mesh.positions[v]);
        ++fixed;
      } else if (margin_distance(v, parts.teeth[0]) < nearest + 1.0) {
        EXPECT_GT(moved, 0.1);
        ++followed;
      }
    }
    EXPECT_GT(fixed, 0);
    EXPECT_EQ(followed > 0, follow > 0);
    EXPECT_EQ(morph_quality(a.mesh, parts, out).flipped_faces, 0);
  }
}

TEST(RbfMorph, BadOptionsAreRejected) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  RbfMorphOptions o;
  o.support_radius = 0;
  EXPECT_THROW(rbf_gum_weights(a.mesh, parts, o), InvalidInput);
  o = {};
  o.border_follow_distance = -1;
  EXPECT_THROW(rbf_gum_weights(a.mesh, parts, o), InvalidInput);
  Mesh other = a.mesh;
  other.positions.pop_back();
  EXPECT_THROW(rbf_gum_weights(other, parts), InvalidInput);
}

// A blend anchor (a gum vertex with a prescribed blend of tooth motions) is interpolated: under a translation
// t of its tooth it moves by weight x t; anchors on a tooth vertex or naming a missing tooth are rejected.
TEST(RbfMorph, BlendAnchorsMoveByTheirPrescribedBlend) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  // A gum vertex 2-3 mm from tooth 0's margin, farther from every other margin.
  int chosen = -1;
  for (size_t v = 0; v < a.mesh.positions.size() && chosen < 0; ++v) {
    if (parts.vertex_tooth[v] >= 0) continue;
    double own = 1e9, other = 1e9;
    for (size_t t = 0; t < parts.teeth.size(); ++t) {
      for (int m : parts.teeth[t].margin) {
        const double d = (a.mesh.positions[v] - a.mesh.positions[static_cast<size_t>(m)]).norm();
        (t == 0 ? own : other) = std::min(t == 0 ? own : other, d);
      }
    }
    if (own > 2.0 && own < 3.0 && other > own + 1.0) chosen = static_cast<int>(v);
  }
  ASSERT_GE(chosen, 0);
  RbfMorphOptions o;
  o.blend_anchors = {{chosen, {0, -1}, {0.3, 0.0}, 1.0}};
  const GumMorph morph(a.mesh, parts, rbf_gum_weights(a.mesh, parts, o));
  const GumMorph plain(a.mesh, parts, rbf_gum_weights(a.mesh, parts));
  std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
  motions[0].translation() = Vec3(0, 2, 0);
  std::vector<Vec3> out(a.mesh.positions.size()), out_plain(a.mesh.positions.size());
  ASSERT_TRUE(morph.apply(motions, out));
  ASSERT_TRUE(plain.apply(motions, out_plain));
  const auto c = static_cast<size_t>(chosen);
  EXPECT_NEAR((out[c] - a.mesh.positions[c]).y(), 0.6, 1e-4);                 // 0.3 x 2 mm
  EXPECT_GT(std::abs((out_plain[c] - a.mesh.positions[c]).y() - 0.6), 0.05);  // the RBF alone differs
  RbfMorphOptions bad;
  bad.blend_anchors = {{parts.teeth[0].margin[0], {0, -1}, {0.5, 0.0}, 1.0}};
  EXPECT_THROW(rbf_gum_weights(a.mesh, parts, bad), InvalidInput);
  bad.blend_anchors = {{chosen, {static_cast<int>(parts.teeth.size()), -1}, {0.5, 0.0}, 1.0}};
  EXPECT_THROW(rbf_gum_weights(a.mesh, parts, bad), InvalidInput);
}

}  // namespace
}  // namespace orthoset
