#include "orthoset/segmentation/fdi_numbering.hpp"

#include <gtest/gtest.h>

namespace orthoset {
namespace {

// A lower arch laid out along the arch with the typical widths; +lateral is the patient's right (lower).
std::vector<ToothPlace> lower_arch(const std::vector<int>& skip_positions = {}) {
  const double w[8] = {5.4, 5.9, 6.9, 7.0, 7.1, 11.0, 10.5, 10.0};
  std::vector<ToothPlace> out;
  for (int side : {1, -1}) {
    double s = 0;
    for (int p = 0; p < 7; ++p) {
      const double c = s + w[p] / 2;
      s += w[p];
      if (std::find(skip_positions.begin(), skip_positions.end(), p + 1) != skip_positions.end() && side == 1)
        continue;
      out.push_back({side * c * 1.05, w[p] * 1.05, Vec3(side * c, 0, 0)});
    }
  }
  return out;
}

TEST(FdiNumbering, NumbersACompleteLowerArch) {
  const auto teeth = lower_arch();
  const Numbering n = number_teeth(teeth, Jaw::kLower);
  ASSERT_EQ(n.fdi.size(), 14u);
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(n.fdi[i], 41 + static_cast<int>(i));
  for (size_t i = 7; i < 14; ++i) EXPECT_EQ(n.fdi[i], 31 + static_cast<int>(i - 7));
}

TEST(FdiNumbering, MissingPremolarLeavesItsNumberFree) {
  const auto teeth = lower_arch({4});
  const Numbering n = number_teeth(teeth, Jaw::kLower);
  const std::vector<int> right(n.fdi.begin(), n.fdi.begin() + 6);
  EXPECT_EQ(right, (std::vector<int>{41, 42, 43, 45, 46, 47}));
}

TEST(FdiNumbering, UpperJawMirrorsTheQuadrants) {
  const Numbering n = number_teeth(lower_arch(), Jaw::kUpper);
  EXPECT_EQ(n.fdi[0] / 10, 2);  // +lateral is the patient's left in an upper jaw
  EXPECT_EQ(n.fdi[7] / 10, 1);
}

TEST(FdiNumbering, DetectsTheJawFromIncisorSpacing) {
  EXPECT_EQ(detect_jaw(lower_arch()), Jaw::kLower);  // centres 5.4 mm apart
  std::vector<ToothPlace> upper{{4.3, 8.6, Vec3(4.3, 0, 0)}, {-4.3, 8.6, Vec3(-4.3, 0, 0)}};
  EXPECT_EQ(detect_jaw(upper), Jaw::kUpper);
  EXPECT_EQ(detect_jaw({}), Jaw::kUnknown);
}

}  // namespace
}  // namespace orthoset
