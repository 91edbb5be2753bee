// Which tooth moves a fixed scan border leaves room for.
//
// Where an intra-oral scan is cut close to a margin, the gum between the margin and the (fixed) cut edge is a
// band a few mm wide. Take a margin point m of tooth T and a fixed border point b of the gum near it, e = b -
// m at rest, and let T's motion take m to m'. When m' reaches the plane through b normal to e (its
// displacement along e is at least |e|: pass = (m' - m) . e / |e|^2 >= 1), every path in the gum from b to m'
// runs backward along e somewhere, while at rest (a band straight from m to b) it ran forward: the gum's
// tangent along e turns by more than 90° there, i.e. some face of ANY surface with that border and that
// margin flips (exact for a flat or cylindrical band; a curved band only approximates it). So such a move is
// infeasible with the border fixed, whatever the morph. A move is called feasible here when every pair keeps
// a share of its band: pass <= 1 - min_band_share (default: the gum compressed to no less than a tenth of its
// width).
//
// Measured (docs/gum.md, gum6): on the close-cut scans every collision-free 3 mm / 20° move with pass <= 0.9
// is flip-free and self-intersection-free once the FoldRelaxer has run; the moves with pass >= 1 keep their
// folds (flipped faces, or self-intersections where the relaxer slid the gum over itself).
#pragma once

#include <span>
#include <vector>

#include "orthoset/gum/gum_morph.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct BorderFeasibilityOptions {
  double reach = 8.0;           ///< mm; border points farther than this from a margin point are not paired
  double spacing = 0.3;         ///< mm; margin and border points are thinned to this spacing
  double min_band_share = 0.1;  ///< a feasible move leaves at least this share of every band (pass <= 1 - it)
  /// the arch's scan_border_flags when already computed (gum_morph.hpp); empty = computed here
  std::span<const char> border_flags = {};
};

/// The worst band of one tooth under a motion.
struct BorderPass {
  int tooth = -1;          ///< index into ArchParts::teeth
  double pass = 0.0;       ///< largest (m' - m) . e / |e|^2 over the tooth's (margin, border) pairs
  double band = 0.0;       ///< mm; |e| of that pair
  double toward = 0.0;     ///< mm; (m' - m) . e / |e| of that pair (the margin's advance toward the border)
  int margin_vertex = -1;  ///< arch vertex of that pair's margin point
  int border_vertex = -1;  ///< arch vertex of that pair's border point
};

struct MoveFeasibility {
  bool feasible = true;  ///< no tooth's pass above 1 - min_band_share
  BorderPass worst;      ///< the tooth with the largest pass (tooth -1 when no tooth has a border in reach)
};

class BorderFeasibility {
 public:
  /// The fixed border is the scan border minus the vertices that `weights` lets move (border following).
  /// Throws InvalidInput when `parts` do not belong to `arch` or the options are out of range. O(V + pairs).
  BorderFeasibility(const Mesh& arch, const ArchParts& parts, const GumWeights& weights,
                    const BorderFeasibilityOptions& options = {});

  /// The worst band of tooth t under motion m.
  BorderPass tooth_pass(int t, const Eigen::Isometry3d& m) const noexcept;
  /// The worst band of tooth t in `positions` (the arch as morphed, one position per vertex), where the
  /// border points may have moved too (a border release, gum_deformer.hpp): the pass of a pair is then the
  /// margin's advance relative to its border point, ((m' - m) - (b' - b)) . e / |e|^2. A size mismatch gives
  /// pass 0.
  BorderPass tooth_pass(int t, std::span<const Vec3> positions) const noexcept;
  /// Every tooth under its motion (ArchParts order); an empty result for a size mismatch. Never throws,
  /// allocates nothing; O(pairs of the moved teeth).
  MoveFeasibility check(std::span<const Eigen::Isometry3d> motions) const noexcept;
  double limit() const noexcept { return 1.0 - options_.min_band_share; }
  size_t num_pairs() const noexcept { return margin_.size(); }

 private:
  /// The pair of tooth t with the largest advance(pair) . e / |e|^2 (t valid).
  template <class Advance>
  BorderPass worst_pair(int t, Advance&& advance) const noexcept;
  BorderFeasibilityOptions options_;
  size_t num_vertices_ = 0;
  std::vector<int> offset_;  ///< per tooth: its pairs offset_[t] .. offset_[t+1]-1
  std::vector<int> margin_, border_;
  std::vector<Vec3> margin_pos_, e_;  ///< rest margin point and e = b - m per pair
};

}  // namespace orthoset
