// Teeth and their FDI numbers chosen together from the crown pieces found along an arch.
//
// The pieces (connected parts of the crown surface between concave grooves, see auto_seeding.hpp) do not
// map one to one onto teeth: a molar's cusps are cut apart by its fissures, two incisors can be joined by
// a weak interproximal groove, and folds of the gingiva look like small crowns. So the partition of the
// pieces into teeth and the teeth's numbers are chosen by one dynamic programme per side of the midline:
// the pieces, ordered by distance from the midline, are either left out (cost `discard_cost`, given per
// piece: high for a large crown-like piece, low for a speck or a piece off the arch) or grouped into runs
// of consecutive pieces that form one tooth at a position p (1..8, strictly increasing from the midline),
// or a single piece is cut across the arch into two or three teeth at consecutive positions. A tooth at
// position p costs
//   |d - k c_p| + width_weight * |w + erosion - k W_p| + gap_weight * (gaps inside the group)
// (d = the group's centre, w = its extent along the arch, mm; c_p, W_p = typical centre and mesio-distal
// width of position p; k = per-side scale in [min_scale, max_scale]); every position left free between
// two teeth (a missing tooth) costs `skip_cost`, so a missing tooth leaves its number free instead of
// shifting its neighbours. The midline is searched within `midline_range` of the arch apex (pieces across
// it are cut there), and the jaw's widths are those of the upper or the lower jaw.
#pragma once

#include <vector>

#include "orthoset/io/labels.hpp"

namespace orthoset {

struct ArchPiece {
  std::vector<double> s;     ///< mm: signed arch position of each vertex of the piece
  std::vector<double> area;  ///< mm²: area of each vertex (same length as s)
  double discard_cost = 10;  ///< cost (mm-equivalent) of leaving the piece out of every tooth
  /// Low (gingiva-like, its top well below the crowns): its extent along the arch leaves out
  /// PartitionOptions::low_extent_trim of its area at either end.
  bool low = false;
};

struct PartitionOptions {
  double width_weight = 0.5;
  double type_weight = 2.0;       ///< per mm of width mismatch beyond type_tolerance (a premolar is no molar)
  double type_tolerance = 2.0;    ///< mm
  double erosion = 1.0;           ///< mm: a crown's pieces together are narrower than the crown by this
  double gap_weight = 2.0;        ///< per mm of arch left empty between the pieces of one tooth
  double overlap_weight = 0.0;    ///< per mm a tooth's pieces reach back over the previous pieces' extent
  double overlap_min_area = 5.0;  ///< mm²: smaller pieces do not count for the overlap
  double skip_cost = 2.0;         ///< per position left free between two teeth (or before the first)
  double split_cost = 1.0;        ///< per extra tooth cut out of one piece
  double min_scale = 0.85, max_scale = 1.15, scale_step = 0.01;
  double scale_symmetry_weight = 100;  ///< cost per unit of scale difference between the two sides
  double midline_range = 3.0;          ///< mm either side of the arch apex (and of each midline_prior)
  double midline_weight = 0.5;         ///< cost per mm of midline away from the apex (or the nearest prior)
  std::vector<double> midline_priors;  ///< mm of arch position: more likely midlines besides the apex (0)
  double midline_cut_cost = 3.0;       ///< for a piece cut in two even halves at the midline
  double midline_step = 0.5;           ///< mm
  int max_group = 6;                   ///< pieces in one tooth at most
  bool neutral_widths = false;  ///< the mean of both jaws' widths (to tell the jaws apart), numbered as `jaw`
  double max_tooth_width = 14;  ///< mm: a group wider than this is not one tooth
  /// Share of a low piece's area left out at either end of its extent along the arch: a gingival strip
  /// whose tail runs along the gingiva behind the last molar would make every group over it too wide.
  double low_extent_trim = 0.25;
  /// Positions (1..8) that may be missing with their space closed (extractions): on a side, at most one;
  /// no tooth takes it and the expected centres behind it move towards the midline by its width.
  std::vector<int> closed_positions = {3, 4, 5};
  double closed_space_cost = 4.0;  ///< for a side with a closed space (besides the position's skip_cost)
  /// Grooves between pieces (PieceGroove): a tooth over two pieces parted by a groove deeper than
  /// groove_deep pays groove_weight per mm beyond it; a tooth cut off from a piece (just before it along
  /// the arch) that it meets at a pass shallower than groove_shallow pays groove_cut_weight per mm short.
  double groove_weight = 2.0;
  double groove_deep = 1.5;  ///< mm
  double groove_cut_weight = 2.0;
  double groove_shallow = 0.7;  ///< mm
};

/// A part of a piece: its vertices with arch position in [s_lo, s_hi).
struct PiecePart {
  int piece = -1;
  double s_lo = -1e300, s_hi = 1e300;  ///< mm
};

struct PartitionTooth {
  int fdi = 0;
  std::vector<PiecePart> parts;
  double centre = 0, width = 0;  ///< mm: arch position of the centre, extent along the arch
};

struct ArchPartition {
  double cost = 0;
  double midline = 0;                 ///< mm of arch position
  std::vector<PartitionTooth> teeth;  ///< ascending arch position
};

/// The groove between two pieces: how far (mm) the highest pass from one to the other lies below the
/// lower of their two tops (auto_seeding.hpp). Shallow between the cusps of one crown, deep between crowns.
struct PieceGroove {
  int a = -1, b = -1;  ///< indices into the pieces
  double depth = 0;    ///< mm
};

/// Partitions `pieces` into teeth numbered for `jaw` (kUpper or kLower; kUnknown is treated as kUpper).
/// Positive arch positions are the patient's left in an upper jaw and the right in a lower one
/// (fdi_numbering.hpp). `grooves` (optional, any order, unknown pairs left out) price the grouping.
/// Throws nothing; no pieces give no teeth.
ArchPartition partition_arch(const std::vector<ArchPiece>& pieces, Jaw jaw,
                             const PartitionOptions& options = {},
                             const std::vector<PieceGroove>& grooves = {});

}  // namespace orthoset
