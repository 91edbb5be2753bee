// Cues of the jaw (upper or lower) read from the front teeth, in the scan's own arch frame (arch_frame.hpp),
// so they hold in any orientation. They join the palate, the width fit and the occlusal bend of
// auto_seeding.hpp in one logistic score (weights in AutoSeedOptions, fitted on the corpus: docs).
//
// - Narrow front crowns: lower incisors are the narrowest crowns of either jaw (5.2-5.4 mm mesio-distally,
//   all four alike); the upper central incisors are 8.6 mm wide and only the laterals, 9-15 mm from the
//   midline, are narrow. So a lower arch shows several narrow crown pieces within 10 mm of its midline,
//   an upper one none or one (front_narrow_pieces).
// - The incisal profile: the highest surface near the crown curve along the front of the arch, folded
//   about the midline. The upper laterals stand shorter than the centrals and the canines, the lower
//   incisors and canines are nearly level (incisal_profile).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/segmentation/arch_frame.hpp"

namespace orthoset {

/// A crown piece as seen along the arch (auto_seeding.hpp).
struct FrontPiece {
  double position = 0;  ///< mm: area-weighted mean arch position
  double width = 0;     ///< mm: extent along the arch between its 5 % and 95 % area quantiles
  double top = 0;       ///< mm: its highest vertex relative to the local crown level
  double offset = 0;    ///< mm: its centroid's offset from the crown curve
};

struct FrontPieceOptions {
  double radius = 10.0;     ///< mm of arch from the midline: the front
  double min_width = 3.8;   ///< mm: narrower pieces are cusp or papilla fragments...
  double max_width = 6.0;   ///< mm: ...and wider ones upper incisors or joined crowns
  double top_depth = 1.5;   ///< mm: pieces whose top lies deeper below the crown level do not count
  double max_offset = 4.0;  ///< mm from the crown curve
};

/// The number of narrow crown pieces in the front of the arch, around `midline` (mm of arch position).
int front_narrow_pieces(const std::vector<FrontPiece>& pieces, double midline,
                        const FrontPieceOptions& options = {});

/// mm: the extent of a piece along the arch between the `lo` and `hi` quantiles of its area (0 <= lo <=
/// hi <= 1), from the arch position `s` (mm) and the area `area` (mm²) of each of its vertices (same
/// length); 0 when empty.
double quantile_extent(std::span<const double> s, std::span<const double> area, double lo, double hi);

struct IncisalProfileOptions {
  double band = 4.0;                                     ///< mm either side of the crown curve
  double bin = 0.5;                                      ///< mm of arch
  std::array<double, 4> edges = {0.0, 6.0, 12.0, 18.0};  ///< mm from the midline: the profile's three spans
};

/// The incisal profile around `midline` (mm of arch position along `curve`): the highest surface (height
/// along the frame's occlusal axis) of the vertices within options.band of the curve, per options.bin of
/// arch, folded about the midline; per span between consecutive edges the median of the bins' tops
/// relative to the highest top of all spans (mm, <= 0; -3 for a span with no surface). O(V).
std::array<double, 3> incisal_profile(const Mesh& mesh, const CrownCurve& curve, double midline,
                                      const IncisalProfileOptions& options = {});

}  // namespace orthoset
