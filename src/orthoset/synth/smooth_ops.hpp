// Smooth Boolean operations on distance-like fields (polynomial smooth minimum, Quilez).
//
// smooth_min(a, b, k) equals min(a, b) where |a - b| >= k and is at most k / 4 below it elsewhere; it
// keeps the Lipschitz constant of its arguments, so a union of distance fields stays distance-like. The
// blend fillets a concave corner between two surfaces with a radius of about k (mm).
#pragma once

#include <algorithm>
#include <cmath>

namespace orthoset {

/// Smooth union of two fields; k (mm) > 0 is the blend width, k <= 0 gives the plain minimum.
inline double smooth_min(double a, double b, double k) {
  if (k <= 0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

/// Smooth intersection: -smooth_min(-a, -b, k).
inline double smooth_max(double a, double b, double k) {
  return -smooth_min(-a, -b, k);
}

}  // namespace orthoset
