// Widening the interdental papillae before a gum morph.
//
// Why: on real scans neighbouring crowns touch, so after the cut (tooth_extraction.hpp) the gum between
// them is a strip of one or two rings (0.2-0.8 mm) with almost no free vertex. Every gum morph moves a
// face of that strip by the rigid motions of its corners alone, so a crown moved 1 mm against a still
// neighbour folds the strip (measured: ~300 flipped faces over 14 teeth x 9 moves at 1 mm / 6.7° on
// t3ds-013H18FF-upper, every one in the strip). Handing the crown faces near a neighbour's margin to the
// gum gives the strip free vertices and a width of `width` mm, so the shear spreads over it (docs/gum.md:
// 0 flips up to 2 mm / 13° with 2 mm). Cost: that part of the crown (the interproximal surface near the
// contact, which a scanner barely sees) now deforms with the gum instead of moving rigidly.
#pragma once

#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

/// Moves every crown face with a corner closer than `width` (mm, straight line) to the margin of another
/// tooth into the gum, then re-cuts the arch (extract_parts_from_face_labels: each crown stays one disk
/// with one margin loop). A tooth the re-cut would drop (a crown narrower than about twice `width`, e.g. a
/// lower incisor at 3 mm) is cut back by a narrower width instead, 0.25 mm less per re-cut until it is kept
/// (below 0.5 mm it keeps its faces as cut), so every tooth of `parts` is kept and widened as far as it
/// allows. width <= 0 returns `parts` unchanged. Throws InvalidInput when `parts` do not belong to `arch`.
/// O(F) per re-cut (one re-cut unless a tooth is narrowed).
ArchParts widen_papillae(const Mesh& arch, const ArchParts& parts, double width);

}  // namespace orthoset
