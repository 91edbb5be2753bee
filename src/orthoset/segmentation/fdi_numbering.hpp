// FDI numbers for the teeth found along an arch, from their place in the arch and their size.
//
// Each side of the midline (the arch apex) is numbered on its own: the teeth, ordered by distance from the
// midline, get strictly increasing positions 1..8 minimising
//   sum |d_i - k c_p| + width_weight * |w_i - k W_p|
// where d_i is the tooth's centre (arch length from the midline, mm), w_i its width along the arch, c_p and
// W_p the typical centre and width of position p (mean mesio-distal crown widths of the jaw), and k a
// per-side scale in [0.85, 1.15] (arch size varies between patients). A missing tooth therefore leaves its
// number free instead of shifting its neighbours. The side that is the patient's right follows from the
// jaw: patient right = anterior x superior, superior = -occlusal for the upper jaw, +occlusal for the lower.
// Jaw kUnknown is decided from the two teeth next to the midline: central incisors are 7.1-10.7 mm apart
// (centre to centre) in upper jaws and 4.3-6.6 mm in lower jaws (shared/data/README.md), split at 6.9 mm.
#pragma once

#include <vector>

#include "orthoset/io/labels.hpp"
#include "orthoset/segmentation/crown_widths.hpp"  // mean_crown_width, the widths the numbering uses

namespace orthoset {

struct ToothPlace {
  double arch_position = 0;      ///< mm, signed arc length of the centre from the midline (+ = +lateral side)
  double width = 0;              ///< mm, extent along the arch
  Vec3 centroid = Vec3::Zero();  ///< mm
};

struct NumberingOptions {
  double width_weight = 0.5;
};

struct Numbering {
  std::vector<int> fdi;     ///< one per input tooth
  Jaw jaw = Jaw::kUnknown;  ///< the jaw used (given or detected)
};

/// `teeth` in any order. Throws nothing; an empty input gives an empty result.
Numbering number_teeth(const std::vector<ToothPlace>& teeth, Jaw jaw, const NumberingOptions& options = {});

struct SpacingNumberingOptions {
  double skip_cost = 2.0;  ///< mm-equivalent, per position left free (before the first tooth too)
  double min_scale = 0.85, max_scale = 1.15, scale_step = 0.01;  ///< of the mean crown widths
  int first_position = 0;  ///< 1..8: the first tooth's position, fixed (0: chosen like the others)
};

/// Positions 1..8 (strictly increasing) for the teeth of one side of an arch from their spacing alone:
/// `centroids` (mm) ordered from the midline outwards, `midline` a point on the midline (mm), distances
/// measured in the plane perpendicular to `occlusal` (unit). By dynamic programming it minimises
///   |d_1 - k c_p1| + sum_i |d_i - k (c_pi - c_p(i-1))| + skip_cost * (positions left free)
/// with d_1 the first centroid's distance from the midline point, d_i the distance between neighbouring
/// centroids, c_p the mean centres of `jaw`'s widths (kUnknown: upper) and k the side's scale. Distances
/// between centroids, not along an arch curve: a curve fitted through the crowns runs labial of the front
/// teeth's centroids and stretches arc lengths there. Invariant under rigid motions (of the points and the
/// direction together). Empty for no teeth or more than 8.
std::vector<int> number_side_by_spacing(const std::vector<Vec3>& centroids, const Vec3& midline,
                                        const Vec3& occlusal, Jaw jaw,
                                        const SpacingNumberingOptions& options = {});

struct SpacingNumbering {
  std::vector<int> positions;  ///< as number_side_by_spacing's result
  double cost = 0;             ///< mm-equivalent: the minimised sum (infinite when `positions` is empty)
};

/// number_side_by_spacing with the cost of its fit, to compare numberings of different sets of teeth (one
/// tooth given to one side or the other, one region counted as one tooth or two).
SpacingNumbering fit_side_by_spacing(const std::vector<Vec3>& centroids, const Vec3& midline,
                                     const Vec3& occlusal, Jaw jaw,
                                     const SpacingNumberingOptions& options = {});

/// The cost fit_side_by_spacing minimises, for the given `positions` (one per centroid, strictly increasing,
/// 1..8) at the best scale: to compare a numbering with the best one. Infinite for positions that are not
/// such a list.
double spacing_cost(const std::vector<Vec3>& centroids, const Vec3& midline, const Vec3& occlusal, Jaw jaw,
                    const std::vector<int>& positions, const SpacingNumberingOptions& options = {});

/// Detects the jaw from the spacing of the two teeth nearest the midline (kUnknown with < 2 teeth).
Jaw detect_jaw(const std::vector<ToothPlace>& teeth);

}  // namespace orthoset
