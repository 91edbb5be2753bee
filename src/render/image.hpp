// An 8-bit RGB raster image in memory, and PNG files (libpng) to and from it.
//
// Pixels are stored row by row from the TOP row down (y = 0 is the top of the picture, as in PNG),
// three bytes per pixel (R, G, B). Coordinates are in pixels, (0, 0) = top-left corner.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes, top row first

  Image() = default;
  Image(int w, int h, Color fill = {255, 255, 255, 255});

  bool empty() const noexcept { return width <= 0 || height <= 0; }
  bool contains(int x, int y) const noexcept { return x >= 0 && y >= 0 && x < width && y < height; }
  /// The pixel at (x, y); precondition contains(x, y). Alpha is always 255.
  Color at(int x, int y) const;
  /// Sets (x, y) when it is inside the image, ignores it otherwise.
  void set(int x, int y, Color c);
  /// Mixes c over (x, y) with opacity alpha in [0, 1]; ignores pixels outside.
  void blend(int x, int y, Color c, double alpha);
  /// Fills the rectangle [x0, x1) x [y0, y1), clipped to the image.
  void fill_rect(int x0, int y0, int x1, int y1, Color c);
};

struct PngOptions {
  /// zlib level 0..9: 0 = store, 9 = smallest. 3 is ~3x faster than 6 at +10% size on renders.
  int compression = 3;
};

/// Writes `image` as an 8-bit RGB PNG, atomically (temporary file in the same folder, then rename).
/// Throws InvalidInput for an empty image, IoError naming the file when it cannot be written.
void write_png(const Image& image, const std::filesystem::path& path, const PngOptions& options = {});

/// Reads any 8-bit or 16-bit PNG (grey, palette, RGB, with or without alpha; alpha is dropped onto
/// black) into RGB. Throws IoError when the file cannot be opened, FormatError when it is no valid PNG.
Image read_png(const std::filesystem::path& path);

}  // namespace orthoset
