// Colour maps for per-vertex scalar fields (curvature, distances), shared by the CLI and the GUI.
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// Diverging blue-white-red map: t = -1 blue, 0 white, +1 red; t is clamped to [-1, 1].
Color diverging_color(double t);

/// Colours `values` with diverging_color(value / range). range <= 0 picks the 95th percentile of
/// |value| (so a few outliers do not wash the map out); non-finite values come out grey.
std::vector<Color> colorize_diverging(const std::vector<double>& values, double range = 0.0);

/// The q-quantile (0..1) of |values| over finite entries; 0 when there are none.
double abs_quantile(const std::vector<double>& values, double q);

}  // namespace orthoset
