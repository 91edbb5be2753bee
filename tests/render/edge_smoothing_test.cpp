#include "render/edge_smoothing.hpp"

#include <gtest/gtest.h>

namespace orthoset {
namespace {

TEST(EdgeSmoothing, SoftensAStepAndLeavesFlatAreasAlone) {
  Image img(20, 20, {255, 255, 255, 255});
  img.fill_rect(0, 10, 20, 20, {0, 0, 0, 255});  // horizontal edge between rows 9 and 10
  smooth_edges(img, {0, 0, 20, 20});
  EXPECT_EQ(img.at(5, 3), (Color{255, 255, 255, 255}));
  EXPECT_EQ(img.at(5, 15), (Color{0, 0, 0, 255}));
  // The rows next to the edge take a share of the other side.
  EXPECT_LT(img.at(5, 9).r, 255);
  EXPECT_GT(img.at(5, 9).r, 128);
  EXPECT_GT(img.at(5, 10).r, 0);
  EXPECT_LT(img.at(5, 10).r, 128);
  // Outside the region nothing changes.
  Image other(20, 20, {255, 255, 255, 255});
  other.fill_rect(0, 10, 20, 20, {0, 0, 0, 255});
  smooth_edges(other, {0, 0, 5, 5});
  EXPECT_EQ(other.at(5, 9), (Color{255, 255, 255, 255}));
}

}  // namespace
}  // namespace orthoset
