// Arch coordinates of plane points: arc length along the arch curve and signed distance from it.
//
// A precomputed grid (cell `cell` mm) around the curve holds, for each node, the arc length s of the
// closest curve point and the signed distance d to it (+ buccal, - lingual); queries interpolate
// bilinearly. d is continuous everywhere (it is a distance), s only away from the medial axis of the
// curve (the palate's midline, far beyond the gum band), where callers do not use it.
// Build: O(curve length x radius^2 / cell^3), parallel over grid rows; query: O(1), no allocation.
#pragma once

#include <vector>

#include "orthoset/synth/arch_form.hpp"

namespace orthoset {

struct ArchCoordinates {
  double s = 0;  ///< arc length of the closest curve point (mm)
  double d = 0;  ///< signed distance to the curve (mm), + on the buccal side
};

class ArchDistanceGrid {
 public:
  /// Covers every point within `radius` (mm) of the curve; nodes farther away read d = +radius.
  ArchDistanceGrid(const ArchCurve& curve, double radius, double cell = 0.2);

  ArchCoordinates at(double x, double y) const noexcept;
  double radius() const noexcept { return radius_; }

 private:
  double x0_ = 0, y0_ = 0, cell_ = 0.2, radius_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<float> s_, d_;
};

}  // namespace orthoset
