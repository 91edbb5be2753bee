#include "orthoset/segmentation/crown_widths.hpp"

namespace orthoset {
namespace {

constexpr CrownWidths kMeanUpper{8.6, 6.6, 7.6, 7.0, 6.6, 10.2, 9.2, 8.6};
constexpr CrownWidths kMeanLower{5.4, 5.9, 6.9, 7.0, 7.1, 11.0, 10.5, 10.0};
constexpr CrownWidths kTextbookUpper{8.5, 6.5, 7.5, 7.0, 6.5, 10.0, 9.0, 8.5};
constexpr CrownWidths kTextbookLower{5.0, 5.5, 6.5, 7.0, 7.0, 11.0, 10.0, 10.0};

constexpr CrownWidths neutral(const CrownWidths& upper, const CrownWidths& lower) {
  CrownWidths out{};
  for (size_t p = 0; p < out.size(); ++p) out[p] = 0.5 * (upper[p] + lower[p]);
  return out;
}

// The table's width of a permanent tooth's type, 0 for any other number.
double type_width(int fdi, const CrownWidths& upper, const CrownWidths& lower) {
  const int quadrant = fdi / 10, position = fdi % 10;
  if (quadrant < 1 || quadrant > 4 || position < 1 || position > 8) return 0.0;
  return (quadrant <= 2 ? upper : lower)[static_cast<size_t>(position - 1)];
}

}  // namespace

const CrownWidths& mean_crown_widths(Jaw jaw) {
  return jaw == Jaw::kLower ? kMeanLower : kMeanUpper;
}

const CrownWidths& neutral_crown_widths() {
  static constexpr CrownWidths kNeutral = neutral(kMeanUpper, kMeanLower);
  return kNeutral;
}

double mean_crown_width(int fdi) {
  return type_width(fdi, kMeanUpper, kMeanLower);
}

double textbook_crown_width(int fdi) {
  return type_width(fdi, kTextbookUpper, kTextbookLower);
}

}  // namespace orthoset
