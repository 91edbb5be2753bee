// Widening the interdental papillae (papilla.hpp): only crown faces change hands, every tooth stays.
#include "orthoset/gum/papilla.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "teeth/arch_fixture.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// Crown faces go to the gum, never the other way, and no crown vanishes: with 3 or 3.5 mm, which would cover
// whole lower incisors of iosseg-066-lower (4 of its 14 teeth were dropped before the guard) and tooth 12 of
// t3ds-013H18FF-upper, those teeth are cut back by a narrower width (0.25 mm steps) instead, so every tooth
// that is widened at 2 mm is widened at every larger width too.
TEST(Papilla, WideningHandsCrownFacesToTheGumAndKeepsEveryTooth) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : {std::string("t3ds-013H18FF-upper"), std::string("iosseg-066-lower")}) {
    SCOPED_TRACE(id);
    const test::Scan s = test::load_scan(id);
    const ArchParts cut = extract_parts(s.mesh, s.labels);
    EXPECT_EQ(widen_papillae(s.mesh, cut, 0.0).face_label, cut.face_label);
    // Per tooth: crown faces handed to the gum.
    auto handed_per_tooth = [&](const ArchParts& wide) {
      std::vector<int> n(cut.teeth.size(), 0);
      for (size_t f = 0; f < cut.face_label.size(); ++f) {
        EXPECT_TRUE(wide.face_label[f] == cut.face_label[f] || wide.face_label[f] == 0) << f;
        if (wide.face_label[f] == cut.face_label[f]) continue;
        for (size_t t = 0; t < cut.teeth.size(); ++t) n[t] += cut.teeth[t].fdi == cut.face_label[f];
      }
      return n;
    };
    std::vector<int> at2;
    for (const double width : {2.0, 3.0, 3.5}) {
      SCOPED_TRACE(width);
      const ArchParts wide = widen_papillae(s.mesh, cut, width);
      ASSERT_EQ(wide.teeth.size(), cut.teeth.size());
      for (size_t t = 0; t < cut.teeth.size(); ++t) EXPECT_EQ(wide.teeth[t].fdi, cut.teeth[t].fdi);
      const std::vector<int> handed = handed_per_tooth(wide);
      if (at2.empty()) at2 = handed;
      for (size_t t = 0; t < cut.teeth.size(); ++t) {
        if (at2[t] > 0) {
          EXPECT_GE(handed[t], at2[t]) << cut.teeth[t].fdi;
        }
      }
    }
    EXPECT_GT(*std::max_element(at2.begin(), at2.end()), 0);
  }
}

}  // namespace
}  // namespace orthoset
