#include "orthoset/geometry/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace orthoset {

Color diverging_color(double t) {
  if (!std::isfinite(t)) return Color{128, 128, 128, 255};
  t = std::clamp(t, -1.0, 1.0);
  // Blue (33, 102, 172) - white (247, 247, 247) - red (178, 24, 43): ColorBrewer RdBu end points.
  const double lo[3] = {33, 102, 172}, mid[3] = {247, 247, 247}, hi[3] = {178, 24, 43};
  const double* end = t < 0.0 ? lo : hi;
  const double s = std::abs(t);
  auto channel = [&](int i) {
    return static_cast<std::uint8_t>(std::lround(mid[i] + s * (end[i] - mid[i])));
  };
  return Color{channel(0), channel(1), channel(2), 255};
}

double abs_quantile(const std::vector<double>& values, double q) {
  std::vector<double> a;
  a.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) a.push_back(std::abs(v));
  }
  if (a.empty()) return 0.0;
  const auto k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(a.size() - 1));
  std::nth_element(a.begin(), a.begin() + static_cast<long>(k), a.end());
  return a[k];
}

std::vector<Color> colorize_diverging(const std::vector<double>& values, double range) {
  if (range <= 0.0) range = abs_quantile(values, 0.95);
  if (range <= 0.0) range = 1.0;
  std::vector<Color> out(values.size());
  for (size_t i = 0; i < values.size(); ++i) out[i] = diverging_color(values[i] / range);
  return out;
}

}  // namespace orthoset
