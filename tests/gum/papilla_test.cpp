// Widening the interdental papillae (papilla.hpp): only crown faces change hands, every tooth stays.
#include "orthoset/gum/papilla.hpp"

#include <gtest/gtest.h>

#include "teeth/arch_fixture.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// Crown faces go to the gum, never the other way, and no crown vanishes: with 3 mm, which covers whole
// lower incisors of iosseg-066-lower (4 of its 14 teeth were dropped before the guard) and one tooth of
// t3ds-013H18FF-upper, those teeth keep their faces as cut; with 2 mm every tooth is widened.
TEST(Papilla, WideningHandsCrownFacesToTheGumAndKeepsEveryTooth) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : {std::string("t3ds-013H18FF-upper"), std::string("iosseg-066-lower")}) {
    SCOPED_TRACE(id);
    const test::Scan s = test::load_scan(id);
    const ArchParts cut = extract_parts(s.mesh, s.labels);
    EXPECT_EQ(widen_papillae(s.mesh, cut, 0.0).face_label, cut.face_label);
    for (const double width : {2.0, 3.0}) {
      SCOPED_TRACE(width);
      const ArchParts wide = widen_papillae(s.mesh, cut, width);
      ASSERT_EQ(wide.teeth.size(), cut.teeth.size());
      for (size_t t = 0; t < cut.teeth.size(); ++t) EXPECT_EQ(wide.teeth[t].fdi, cut.teeth[t].fdi);
      size_t handed = 0;
      for (size_t f = 0; f < cut.face_label.size(); ++f) {
        EXPECT_TRUE(wide.face_label[f] == cut.face_label[f] || wide.face_label[f] == 0) << f;
        handed += wide.face_label[f] != cut.face_label[f];
      }
      EXPECT_GT(handed, 0u);
    }
  }
}

}  // namespace
}  // namespace orthoset
