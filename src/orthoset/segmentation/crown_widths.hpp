// The mesio-distal crown widths of the permanent teeth: one table for the whole segmentation module.
//
// Two sets of values are in use, both per tooth type (position 1..8 of the upper or of the lower jaw):
// - mean_crown_widths / mean_crown_width: the widths the numbering fits (arch_partition, fdi_numbering,
//   the rules of automatic_segmentation that compare a region with its type). Means of measured
//   permanent dentitions in tenths of a millimetre (since c9c6011; the source was not recorded), within
//   0.4 mm of the textbook table below;
// - textbook_crown_width: Wheeler's Dental Anatomy, Physiology and Occlusion, the mesio-distal crown
//   diameters of its table of average crown measurements, in half millimetres (the synthetic arches of
//   src/orthoset/synth use the same source), except the lower canine (6.5, Wheeler 7.0) and the lower
//   second molar (10.0, Wheeler 10.5). typical_crown_width (crown_shape.hpp: the flood's size limits and
//   free radii, the seeded mode's crown shapes) is this table.
// One set for both was measured on the whole corpus and dropped (docs/segmentation.md, "Automatic
// numbering, round 17 (seg17b)"): the flood with the means cost automatic FDI id 0.9537 -> 0.9477 and
// seeded IoU 0.9333 -> 0.9321; the numbering with the textbook widths cost id 0.9537 -> 0.9175. Each set
// is what its users' thresholds were measured with.
#pragma once

#include <array>

#include "orthoset/io/labels.hpp"

namespace orthoset {

/// mm: one width per position, index 0 = central incisor .. 7 = third molar.
using CrownWidths = std::array<double, 8>;

/// The mean widths of one jaw's teeth (Jaw::kUnknown: the upper jaw's).
const CrownWidths& mean_crown_widths(Jaw jaw);

/// The mean of the upper and the lower jaw's mean widths, position by position (a jaw not known yet).
const CrownWidths& neutral_crown_widths();

/// mm: mean_crown_widths of tooth `fdi`'s type (permanent teeth, FDI 11..48); 0 for any other number.
double mean_crown_width(int fdi);

/// mm: the textbook width of tooth `fdi`'s type (permanent teeth, FDI 11..48); 0 for any other number.
double textbook_crown_width(int fdi);

}  // namespace orthoset
