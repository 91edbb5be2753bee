#include "render/font.hpp"

#include <gtest/gtest.h>

#include <set>

namespace orthoset {
namespace {

TEST(Font, DigitsAndLettersAreDistinctAndInked) {
  std::set<std::vector<unsigned char>> seen;
  for (char c = 33; c < 127; ++c) {
    const unsigned char* rows = glyph_rows(c);
    std::vector<unsigned char> g(rows, rows + 7);
    int ink = 0;
    for (const unsigned char r : g) {
      EXPECT_LT(r, 32) << "glyph '" << c << "' is wider than 5 columns";
      ink += __builtin_popcount(r);
    }
    EXPECT_GT(ink, 0) << c;
    EXPECT_TRUE(seen.insert(g).second) << "glyph '" << c << "' repeats another";
  }
  EXPECT_EQ(glyph_rows('\x01'), glyph_rows('?'));
}

TEST(Font, DrawsWhereTextWidthSays) {
  Image img(100, 30, {255, 255, 255, 255});
  const TextStyle style{2, {0, 0, 0, 255}};
  draw_text(img, 5, 5, "-0.25", style);
  EXPECT_EQ(text_width("-0.25", style), (5 * 6 - 1) * 2);
  EXPECT_EQ(text_height(style), 14);
  int minx = 1000, maxx = -1, miny = 1000, maxy = -1;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y).r == 0) {
        minx = std::min(minx, x);
        maxx = std::max(maxx, x);
        miny = std::min(miny, y);
        maxy = std::max(maxy, y);
      }
    }
  }
  EXPECT_GE(minx, 5);
  EXPECT_LT(maxx, 5 + text_width("-0.25", style));
  EXPECT_GE(miny, 5);
  EXPECT_LT(maxy, 5 + text_height(style));
}

}  // namespace
}  // namespace orthoset
