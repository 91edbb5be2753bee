// Colours for per-vertex data: the fixed FDI tooth palette and colour maps for scalar fields.
//
// FDI palette (sRGB). Tooth position p = last digit (1 = central incisor .. 8 = third molar); the
// patient's right (quadrants 1, 4) and left (2, 3) use different colours so the midline shows; upper
// and lower teeth of one position and side share a colour (they are never in one mesh). Primary teeth
// (quadrants 5-8) take the colour of the permanent tooth of the same position and side.
//
//   p   right (11-18, 41-48)      left (21-28, 31-38)
//   1   ( 31,119,180) blue        (158,202,225) light blue
//   2   (255,127, 14) orange      (255,170, 60) amber
//   3   ( 44,160, 44) green       (152,223,138) light green
//   4   (214, 39, 40) red         (250,235, 30) yellow
//   5   (148,103,189) purple      (197,176,213) lavender
//   6   (140, 86, 75) brown       ( 60, 60,160) indigo
//   7   (188,189, 34) olive       (219,219,141) light olive
//   8   ( 23,190,207) cyan        (  0,110,110) teal
//   gingiva (label 0): (232,160,160) gum pink; any other label: (128,128,128) grey.
#pragma once

#include <string>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

inline constexpr Color kGingivaColor = {232, 160, 160, 255};
inline constexpr Color kUnknownLabelColor = {128, 128, 128, 255};
/// Default colour of a mesh without per-vertex colours: a light enamel/plaster tone.
inline constexpr Color kPlasterColor = {226, 222, 208, 255};

/// The palette colour of an FDI label (0 = gingiva); grey for anything that is not a valid FDI number.
Color fdi_color(int fdi);
/// One palette colour per vertex.
std::vector<Color> label_colors(const std::vector<int>& fdi_labels);

enum class ColorMap {
  kViridis,   ///< perceptually uniform, dark purple -> yellow: for fields of one sign
  kCoolWarm,  ///< diverging blue -> light grey -> red: for signed fields centred on 0
};

/// Colour of t in [0, 1] (clamped; NaN gives the grey of kUnknownLabelColor).
Color colormap_color(ColorMap map, double t);

/// The range a scalar field is shown over, and the map. Values outside clamp to the ends.
struct ScalarRange {
  double min = 0.0;
  double max = 1.0;
  ColorMap map = ColorMap::kViridis;
};

struct ScalarRangeOptions {
  double low_percentile = 2.0;    ///< % of the values below the shown range (robust to outliers)
  double high_percentile = 98.0;  ///< %
  /// When the field takes both signs, use kCoolWarm over a range symmetric about 0.
  bool symmetric_when_signed = true;
};

/// A robust range for `values` (non-finite values are ignored). Throws InvalidInput when no value is
/// finite. A constant field gets a range of +-0.5 around its value.
ScalarRange auto_range(const std::vector<double>& values, const ScalarRangeOptions& options = {});

/// One colour per value over `range`.
std::vector<Color> scalar_colors(const std::vector<double>& values, const ScalarRange& range);

}  // namespace orthoset
