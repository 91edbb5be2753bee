#include "render/edge_smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace orthoset {

void smooth_edges(Image& image, const Viewport& region, const EdgeSmoothingOptions& options) {
  const int x0 = std::max(region.x, 1), y0 = std::max(region.y, 1);
  const int x1 = std::min(region.x + region.width, image.width) - 1;
  const int y1 = std::min(region.y + region.height, image.height) - 1;
  if (x1 <= x0 || y1 <= y0) return;
  const size_t w = static_cast<size_t>(image.width);
  std::vector<std::uint8_t> luma(static_cast<size_t>(image.width) * static_cast<size_t>(image.height));
  for (size_t i = 0; i < luma.size(); ++i) {
    const std::uint8_t* p = image.rgb.data() + 3 * i;
    luma[i] = static_cast<std::uint8_t>((77 * p[0] + 150 * p[1] + 29 * p[2]) >> 8);
  }
  const std::vector<std::uint8_t> src = image.rgb;
  const int wt = static_cast<int>(std::lround(256.0 * std::clamp(options.weight, 0.0, 1.0)));  // of 256
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const size_t i = static_cast<size_t>(y) * w + static_cast<size_t>(x);
      const int l = luma[i], n = luma[i - w], s = luma[i + w], e = luma[i + 1], west = luma[i - 1];
      const int hi = std::max({l, n, s, e, west}), lo = std::min({l, n, s, e, west});
      if (hi - lo < options.threshold) continue;
      // Second differences: a larger one across the vertical pair means a horizontal edge.
      const bool horizontal = std::abs(n + s - 2 * l) >= std::abs(e + west - 2 * l);
      const size_t a = horizontal ? i - w : i - 1, b = horizontal ? i + w : i + 1;
      for (size_t c = 0; c < 3; ++c) {
        const int v = (256 - wt) * src[3 * i + c] + (wt * (src[3 * a + c] + src[3 * b + c]) >> 1);
        image.rgb[3 * i + c] = static_cast<std::uint8_t>((v + 128) >> 8);
      }
    }
  }
}

}  // namespace orthoset
