#include "render/palette.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "orthoset/mesh/error.hpp"
#include "render/overlay.hpp"

namespace orthoset {
namespace {

int distance(Color a, Color b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

TEST(Palette, NeighbouringTeethAndTheGumAreClearlyDifferent) {
  for (const int q : {1, 2, 3, 4}) {
    for (int p = 1; p <= 8; ++p) {
      const Color c = fdi_color(10 * q + p);
      EXPECT_GT(distance(c, kGingivaColor), 90) << 10 * q + p;
      EXPECT_GT(distance(c, kUnknownLabelColor), 60) << 10 * q + p;
      if (p < 8) {
        EXPECT_GT(distance(c, fdi_color(10 * q + p + 1)), 90) << 10 * q + p;
      }
    }
  }
  EXPECT_GT(distance(fdi_color(11), fdi_color(21)), 90);  // the midline shows
  EXPECT_GT(distance(fdi_color(31), fdi_color(41)), 90);
  EXPECT_EQ(fdi_color(11), fdi_color(41));  // same side and position share a colour
  EXPECT_EQ(fdi_color(21), fdi_color(31));
  EXPECT_EQ(fdi_color(51), fdi_color(11));  // primary teeth take the permanent colour
  EXPECT_EQ(fdi_color(0), kGingivaColor);
  EXPECT_EQ(fdi_color(19), kUnknownLabelColor);
  EXPECT_EQ(fdi_color(56), kUnknownLabelColor);
  EXPECT_EQ(fdi_color(-3), kUnknownLabelColor);
}

TEST(Palette, ColourMapsRunEndToEnd) {
  EXPECT_EQ(colormap_color(ColorMap::kViridis, 0.0), (Color{68, 1, 84, 255}));
  EXPECT_EQ(colormap_color(ColorMap::kViridis, 1.0), (Color{253, 231, 37, 255}));
  EXPECT_EQ(colormap_color(ColorMap::kViridis, 7.0), colormap_color(ColorMap::kViridis, 1.0));
  EXPECT_EQ(colormap_color(ColorMap::kCoolWarm, 0.5), (Color{221, 220, 220, 255}));
  EXPECT_EQ(colormap_color(ColorMap::kCoolWarm, std::nan("")), kUnknownLabelColor);
  // Viridis brightens monotonically (its point): sum of channels grows.
  int last = -1;
  for (int i = 0; i <= 20; ++i) {
    const Color c = colormap_color(ColorMap::kViridis, i / 20.0);
    const int luma = 30 * c.r + 59 * c.g + 11 * c.b;
    EXPECT_GT(luma, last);
    last = luma;
  }
}

TEST(Palette, AutoRangeIsRobustAndSymmetricForSignedFields) {
  std::vector<double> v;
  for (int i = 0; i < 1000; ++i) v.push_back(i / 1000.0);
  v.push_back(1e9);  // an outlier
  v.push_back(std::numeric_limits<double>::quiet_NaN());
  const ScalarRange r = auto_range(v);
  EXPECT_NEAR(r.min, 0.02, 0.002);
  EXPECT_NEAR(r.max, 0.98, 0.002);
  EXPECT_EQ(r.map, ColorMap::kViridis);
  std::vector<double> s = {-2.0, -1.0, 0.0, 0.5, 1.0};
  const ScalarRange rs = auto_range(s, {0.0, 100.0, true});
  EXPECT_EQ(rs.map, ColorMap::kCoolWarm);
  EXPECT_DOUBLE_EQ(rs.min, -2.0);
  EXPECT_DOUBLE_EQ(rs.max, 2.0);
  const ScalarRange rc = auto_range({3.0, 3.0});
  EXPECT_LT(rc.min, 3.0);
  EXPECT_GT(rc.max, 3.0);
  EXPECT_THROW(auto_range({std::nan("")}), InvalidInput);
  const auto colors = scalar_colors({-2.0, 0.0, 2.0}, rs);
  EXPECT_EQ(colors[0], colormap_color(ColorMap::kCoolWarm, 0.0));
  EXPECT_EQ(colors[2], colormap_color(ColorMap::kCoolWarm, 1.0));
}

TEST(Overlay, TickLabelsHaveSensibleDigits) {
  EXPECT_EQ(format_tick(0.4672, 1.8), "0.47");
  EXPECT_EQ(format_tick(-0.0001, 1.8), "0.00");
  EXPECT_EQ(format_tick(12.5, 40.0), "12.5");
  EXPECT_EQ(format_tick(250.0, 600.0), "250");
}

}  // namespace
}  // namespace orthoset
