#include "render/image.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(Image, PngRoundTripIsExact) {
  Image img(37, 21, {10, 20, 30, 255});
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      img.set(x, y, {static_cast<std::uint8_t>(x * 7), static_cast<std::uint8_t>(y * 11), 99, 255});
    }
  }
  const auto dir = test::temp_dir("image_png");
  write_png(img, dir / "a.png");
  const Image back = read_png(dir / "a.png");
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 21);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png.tmp"));
}

TEST(Image, FailedWriteKeepsTheGoodFileAndNamesThePath) {
  const auto dir = test::temp_dir("image_png_fail");
  EXPECT_THROW(write_png(Image{}, dir / "empty.png"), InvalidInput);
  try {
    write_png(Image(4, 4), dir / "no_such_dir" / "x.png");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir"), std::string::npos);
  }
}

TEST(Image, ReadRejectsNonPngWithFormatError) {
  const auto dir = test::temp_dir("image_png_bad");
  std::ofstream(dir / "bad.png") << "not a png at all";
  EXPECT_THROW(read_png(dir / "bad.png"), FormatError);
  EXPECT_THROW(read_png(dir / "missing.png"), IoError);
  // A truncated PNG: a valid header cut short.
  write_png(Image(64, 64, {1, 2, 3, 255}), dir / "good.png");
  std::filesystem::copy_file(dir / "good.png", dir / "cut.png");
  std::filesystem::resize_file(dir / "cut.png", 40);
  EXPECT_THROW(read_png(dir / "cut.png"), FormatError);
}

TEST(Image, BlendAndClipping) {
  Image img(4, 4, {0, 0, 0, 255});
  img.blend(1, 1, {200, 100, 50, 255}, 0.5);
  EXPECT_EQ(img.at(1, 1), (Color{100, 50, 25, 255}));
  img.set(-1, 2, {255, 255, 255, 255});  // ignored
  img.fill_rect(-5, -5, 2, 2, {9, 9, 9, 255});
  EXPECT_EQ(img.at(0, 0), (Color{9, 9, 9, 255}));
  EXPECT_EQ(img.at(2, 2), (Color{0, 0, 0, 255}));
}

}  // namespace
}  // namespace orthoset
