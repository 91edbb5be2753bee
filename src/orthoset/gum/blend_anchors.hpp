// Blend anchors of the default gum set-up: interior RBF anchors whose motion is a prescribed blend of tooth
// motions, where the RBF interpolant alone falls too steeply for a 3 mm / 20° move.
//
// Why (docs/gum.md, "Flip-free gum in the default set-up"): for a translation t a gum face flips exactly when
// t . grad w < -1 (w the moved tooth's weight), so the weight has to fall from 1 to 0 over more than 3 mm
// along the motion. Two bands are narrower than that:
// - between two touching crowns. Widening the papillae by 3.5 mm (papilla.hpp) makes the band wide enough,
//   but then the handed-over crown part (the proximal surfaces near the contact) follows the RBF
//   interpolant between the two margins, which leaves a point near the contact almost still while its
//   tooth moves (up to 4.9 mm off its rigid motion at 3 mm). A papilla anchor on that part follows its own
//   tooth by w = 1/2 + e / (2 (e + f)) (f: distance to its tooth's new margin, e: to the nearest margin, as
//   cut, of another tooth S) and S by 1 - w: its whole own motion at the new margin, half of it where the
//   crowns touch. So the weight still falls across both handed-over parts, but a handed-over vertex keeps
//   at least half of its tooth's motion (measured: at most 2.3 mm off, less than the 2.5 mm of 2 mm
//   papillae without anchors).
// - between a margin and a scan border cut close to it (a last molar): the RBF interpolant between the
//   margin anchors (1) and the fixed border anchors (0) is steeper than a straight fall; a border anchor at
//   distance d_B >= 1 mm from the border and d_T from the nearest margin, d_B + d_T <= gap, follows that
//   tooth by d_B / (d_B + d_T), the straight fall. The border itself stays fixed.
// - between the margins of two neighbours moving in opposite directions (round 9, the bucco-lingual scissor:
//   neighbours alternating +-(3 mm buccal + 20° rotation), 6 mm / 40° apart): the RBF interpolant between
//   the two margins shears the interdental gum until its sheets cross (46-145 crossing face pairs on two
//   sample scans). An interdental anchor on the gum at distance d_T from the nearest margin (tooth T) and d_S
//   from the nearest margin of another tooth S, d_T + d_S <= interdental_gap, follows T by d_S / (d_T + d_S)
//   and S by the rest: the straight fall from one margin to the other, so the papilla stretches between the
//   two motions instead of shearing.
#pragma once

#include <span>
#include <vector>

#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct BlendAnchorOptions {
  /// mm between papilla anchors (round 9: 2.25, was 2.5; at 2.5 the bucco-lingual scissor of two touching
  /// molars crossed their handed-over parts; denser than 2.25 the interpolant gets wavier and flips the
  /// synthetic arch)
  double papilla_spacing = 2.25;
  double border_gap = 6.0;      ///< mm; border anchors where a margin and the border are closer than this
  double border_spacing = 1.0;  ///< mm between border anchors
  /// mm; interdental anchors on the gum where the margins of two teeth are closer than this (0: none)
  double interdental_gap = 4.5;
  double interdental_spacing = 1.5;  ///< mm between interdental anchors
  /// the arch's scan_border_flags when already computed (gum_morph.hpp); empty = computed here
  std::span<const char> border_flags = {};
};

/// Papilla anchors on the crown parts that widen_papillae handed to the gum (`cut`: the arch as cut,
/// `widened`: widen_papillae of it, the same teeth), border anchors between the margins of `widened` and
/// the scan border, and interdental anchors on the gum between two margins of `widened`, thinned to their
/// spacing (each anchor carries it; an interdental anchor keeps that spacing from the others too). Throws
/// InvalidInput when the segmentations do not belong to `arch`. O(V) plus a few grid queries per kept anchor.
std::vector<BlendAnchor> gum_blend_anchors(const Mesh& arch, const ArchParts& cut, const ArchParts& widened,
                                           const BlendAnchorOptions& options = {});

}  // namespace orthoset
