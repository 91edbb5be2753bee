#include "render/palette.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

constexpr std::array<Color, 8> kRight = {{{31, 119, 180, 255},
                                          {255, 127, 14, 255},
                                          {44, 160, 44, 255},
                                          {214, 39, 40, 255},
                                          {148, 103, 189, 255},
                                          {140, 86, 75, 255},
                                          {188, 189, 34, 255},
                                          {23, 190, 207, 255}}};
constexpr std::array<Color, 8> kLeft = {{{158, 202, 225, 255},
                                         {255, 170, 60, 255},
                                         {152, 223, 138, 255},
                                         {250, 235, 30, 255},
                                         {197, 176, 213, 255},
                                         {60, 60, 160, 255},
                                         {219, 219, 141, 255},
                                         {0, 110, 110, 255}}};

// Control points at equal spacing; viridis sampled from matplotlib's table at 0, 1/8, .., 1.
constexpr std::array<Color, 9> kViridis = {{{68, 1, 84, 255},
                                            {71, 45, 123, 255},
                                            {59, 82, 139, 255},
                                            {44, 114, 142, 255},
                                            {33, 145, 140, 255},
                                            {40, 174, 128, 255},
                                            {94, 201, 98, 255},
                                            {173, 220, 48, 255},
                                            {253, 231, 37, 255}}};
// Moreland's cool-warm diverging map, five control points.
constexpr std::array<Color, 5> kCoolWarm = {{{59, 76, 192, 255},
                                             {144, 178, 254, 255},
                                             {221, 220, 220, 255},
                                             {245, 156, 125, 255},
                                             {180, 4, 38, 255}}};

template <size_t N>
Color sample(const std::array<Color, N>& points, double t) {
  const double x = std::clamp(t, 0.0, 1.0) * static_cast<double>(N - 1);
  const size_t i = std::min(static_cast<size_t>(x), N - 2);
  const double f = x - static_cast<double>(i);
  const auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + f * (static_cast<double>(b) - a)));
  };
  const Color& a = points[i];
  const Color& b = points[i + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), 255};
}

double percentile(std::vector<double>& sorted, double pct) {
  const double x = std::clamp(pct, 0.0, 100.0) / 100.0 * static_cast<double>(sorted.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), sorted.size() - 1);
  const size_t j = std::min(i + 1, sorted.size() - 1);
  const double f = x - static_cast<double>(i);
  return sorted[i] + f * (sorted[j] - sorted[i]);
}

}  // namespace

Color fdi_color(int fdi) {
  if (fdi == 0) return kGingivaColor;
  const int quadrant = fdi / 10;
  const int position = fdi % 10;
  const bool permanent = quadrant >= 1 && quadrant <= 4 && position >= 1 && position <= 8;
  const bool primary = quadrant >= 5 && quadrant <= 8 && position >= 1 && position <= 5;
  if (!permanent && !primary) return kUnknownLabelColor;
  const int q = permanent ? quadrant : quadrant - 4;
  const bool left = q == 2 || q == 3;
  return (left ? kLeft : kRight)[static_cast<size_t>(position - 1)];
}

std::vector<Color> label_colors(const std::vector<int>& fdi_labels) {
  std::vector<Color> out(fdi_labels.size());
  std::transform(fdi_labels.begin(), fdi_labels.end(), out.begin(), fdi_color);
  return out;
}

Color colormap_color(ColorMap map, double t) {
  if (std::isnan(t)) return kUnknownLabelColor;
  return map == ColorMap::kCoolWarm ? sample(kCoolWarm, t) : sample(kViridis, t);
}

ScalarRange auto_range(const std::vector<double>& values, const ScalarRangeOptions& options) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (const double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) throw InvalidInput("The scalar field has no finite value to show.");
  std::sort(finite.begin(), finite.end());
  double lo = percentile(finite, options.low_percentile);
  double hi = percentile(finite, options.high_percentile);
  ScalarRange range;
  if (options.symmetric_when_signed && lo < 0.0 && hi > 0.0) {
    const double m = std::max(-lo, hi);
    return {-m, m, ColorMap::kCoolWarm};
  }
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  range.min = lo;
  range.max = hi;
  return range;
}

std::vector<Color> scalar_colors(const std::vector<double>& values, const ScalarRange& range) {
  std::vector<Color> out(values.size());
  const double span = range.max - range.min;
  for (size_t i = 0; i < values.size(); ++i) {
    const double t = span > 0.0 ? (values[i] - range.min) / span : 0.5;
    out[i] = colormap_color(range.map, t);
  }
  return out;
}

}  // namespace orthoset
