// Blend anchors of the default gum set-up (blend_anchors.hpp) on a real scan.
#include "orthoset/gum/blend_anchors.hpp"

#include <gtest/gtest.h>

#include "orthoset/gum/papilla.hpp"
#include "orthoset/mesh/error.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

// Papilla anchors lie on the crown parts the widening handed to the gum and keep at least half of their own
// tooth's motion (the rest goes to the neighbour); border anchors lie on gum of the cut, at least 1 mm from
// the scan border, and follow one tooth by a fraction in (0, 1); interdental anchors lie on gum of the cut
// and follow their nearest tooth by at least half (the straight fall to the other margin); every kind is
// thinned to its spacing, an interdental anchor from every other anchor too.
TEST(BlendAnchors, PapillaAnchorsKeepHalfTheirToothsMotionAndBorderAnchorsFallToTheBorder) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const test::Scan s = test::load_scan("iosseg-066-lower");
  const ArchParts cut = extract_parts(s.mesh, s.labels);
  const ArchParts wide = widen_papillae(s.mesh, cut, 3.5);
  const BlendAnchorOptions options;
  const std::vector<BlendAnchor> anchors = gum_blend_anchors(s.mesh, cut, wide, options);
  int papilla = 0, border = 0, interdental = 0;
  for (size_t i = 0; i < anchors.size(); ++i) {
    const BlendAnchor& a = anchors[i];
    const auto v = static_cast<size_t>(a.vertex);
    ASSERT_LT(a.vertex, s.mesh.num_vertices());
    EXPECT_LT(wide.vertex_tooth[v], 0);
    if (a.tooth[1] >= 0 && cut.vertex_tooth[v] < 0) {
      ++interdental;
      EXPECT_NE(a.tooth[0], a.tooth[1]);
      EXPECT_GE(a.weight[0], 0.5);
      EXPECT_LT(a.weight[0], 1.0);
      EXPECT_NEAR(a.weight[0] + a.weight[1], 1.0, 1e-12);
      EXPECT_EQ(a.spacing, options.interdental_spacing);
    } else if (a.tooth[1] >= 0) {
      ++papilla;
      EXPECT_EQ(cut.vertex_tooth[v], a.tooth[0]);
      EXPECT_NE(a.tooth[0], a.tooth[1]);
      EXPECT_GE(a.weight[0], 0.5);
      EXPECT_LE(a.weight[0], 1.0);
      EXPECT_NEAR(a.weight[0] + a.weight[1], 1.0, 1e-12);
      EXPECT_EQ(a.spacing, options.papilla_spacing);
    } else {
      ++border;
      EXPECT_LT(cut.vertex_tooth[v], 0);
      EXPECT_GT(a.weight[0], 0.0);
      EXPECT_LT(a.weight[0], 1.0);
      EXPECT_EQ(a.spacing, options.border_spacing);
    }
    const auto kind = [&](const BlendAnchor& b) {
      return b.tooth[1] < 0 ? 0 : cut.vertex_tooth[static_cast<size_t>(b.vertex)] >= 0 ? 1 : 2;
    };
    for (size_t j = 0; j < i; ++j) {
      if (kind(anchors[j]) != kind(a) && kind(a) != 2) continue;
      EXPECT_GE((s.mesh.positions[v] - s.mesh.positions[static_cast<size_t>(anchors[j].vertex)]).norm(),
                a.spacing);
    }
  }
  EXPECT_GT(papilla, 20);
  EXPECT_GT(border, 0);  // the scan is cut about 4 mm behind 37's margin
  EXPECT_GT(interdental,
            0);  // 9: most neighbours on this scan touch (their papilla anchors are handed-over crown)
  BlendAnchorOptions no_border;
  no_border.border_gap = 0;
  no_border.interdental_gap = 0;
  EXPECT_EQ(static_cast<int>(gum_blend_anchors(s.mesh, cut, wide, no_border).size()), papilla);
  EXPECT_TRUE(gum_blend_anchors(s.mesh, cut, cut, no_border).empty());  // nothing handed over
  EXPECT_THROW(gum_blend_anchors(s.mesh, cut,
                                 extract_parts(test::synthetic_arch().mesh, test::synthetic_arch().labels)),
               InvalidInput);
}

}  // namespace
}  // namespace orthoset
