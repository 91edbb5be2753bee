// The mesio-distal crown widths of the permanent teeth: one table for the whole segmentation module.
//
// Two sets of values are in use, both per tooth type (position 1..8 of the upper or of the lower jaw):
// - mean_crown_widths / mean_crown_width: the widths the numbering fits (arch_partition, fdi_numbering,
//   the rules of automatic_segmentation that compare a region with its type). Means of measured
//   permanent dentitions, in tenths of a millimetre (c9c6011; the source was not recorded, the values lie
//   within 0.4 mm of Wheeler's below);
// - textbook_crown_width: Wheeler's Dental Anatomy, Physiology and Occlusion (the "average crown
//   measurements" table, mesio-distal diameter of the crown, rounded to 0.5 mm; the synthetic arches of
//   src/orthoset/synth use the same source), as crown_shape and tooth_segmenter size a flood with them:
//   typical_crown_width (crown_shape.hpp) is this table. The lower canine (6.5 against Wheeler's 7.0)
//   and lower second molar (10.0 against 10.5) are as the flood's limits were measured with them.
// Why both stay: docs/segmentation.md, "Automatic numbering, round 17 (seg17b)".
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
