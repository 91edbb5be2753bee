// The gum's per-update pipeline in the default set-up: the morph (gum_morph.hpp), the move checked against
// the fixed scan border (border_feasibility.hpp), a local release of that border where (and only where) the
// move is infeasible with it fixed, and a relaxation of the folds left (fold_relax.hpp).
//
// Why the release (docs/gum.md, gum7): where an intra-oral scan is cut 1-4 mm from a molar's margin, a 3 mm
// move toward the cut edge can pass it (pass >= 1: no surface with that border and that margin avoids a
// fold). There the cut edge within border_release_distance (6 mm) of the offending tooth's margin follows the
// tooth, 1 - smoothstep(d / 6 mm) of its motion at distance d, and the gum between falls straight from the
// margin to it: the border following of `--border-follow 6`, but for the offending tooth alone and only in
// such a move (its change of the weights is precomputed with the RBF: GumWeights::release_*). A tooth whose
// pass p exceeds the limit L (0.9) gets min(1, (p - L) / release_ramp) of its release, so the cut edge starts
// to move continuously as a drag crosses the limit. Every other border vertex, and the whole border in a
// feasible move, stays bit-exact; the result names the released teeth, how far their cut edge moved
// (released_border() lists its vertices) and the pass left.
//
// Cost per update: the morph, O(border pairs of the moved teeth), O(release entries) of a released tooth, and
// the relaxer's check. update() never throws or allocates; it is not reentrant (one GumDeformer per thread).
#pragma once

#include <span>
#include <vector>

#include "orthoset/gum/border_feasibility.hpp"
#include "orthoset/gum/fold_relax.hpp"
#include "orthoset/gum/gum_morph.hpp"

namespace orthoset {

struct GumDeformerOptions {
  BorderFeasibilityOptions feasibility = {};
  FoldRelaxOptions relax = {};
  /// pass units; a tooth whose pass exceeds the limit by x gets min(1, x / release_ramp) of its border
  /// release (0: all of it at once)
  double release_ramp = 0.1;
  /// the arch's scan_border_flags when already computed (gum_morph.hpp); empty = computed here
  std::span<const char> border_flags = {};
};

/// A tooth whose move the fixed border could not take, and what its release did.
struct ReleasedBorder {
  int tooth = -1;           ///< index into ArchParts::teeth
  BorderPass fixed;         ///< its worst band with the border fixed (pass above the limit)
  double share = 0.0;       ///< of its release applied (0..1]
  BorderPass released;      ///< its worst band with the border as released
  int border_vertices = 0;  ///< scan border vertices its release moved (GumDeformer::released_border)
  double max_shift = 0.0;   ///< mm; the farthest of them moved
};

struct GumUpdateResult {
  bool ok = false;               ///< false: a size mismatch, `positions` untouched
  MoveFeasibility fixed_border;  ///< the move against the fixed border (before any release)
  bool feasible = true;          ///< every tooth's pass within the limit after the release (the relaxer ran)
  /// the released teeth, in ArchParts order; valid until the next update()
  std::span<const ReleasedBorder> released;
  FoldRelaxResult relax;   ///< the relaxer's work (none when !feasible)
  int crossings_left = 0;  ///< gum face pairs still crossing near a released tooth (FoldRelaxer::untangle)
  /// a released tooth's gum (or the relaxed patches) exceeded FoldRelaxOptions::max_untangle_vertices:
  /// crossings there were not checked
  bool crossings_unchecked = false;
};

class GumDeformer {
 public:
  /// Throws as GumMorph, BorderFeasibility and FoldRelaxer do. O(V + F + pairs).
  GumDeformer(const Mesh& arch, const ArchParts& parts, GumWeights weights,
              const GumDeformerOptions& options = {});

  /// Writes every arch vertex position for `motions` (one per tooth, ArchParts order) into `positions`: the
  /// morph, the border release of each tooth whose move the fixed border cannot take, then the fold
  /// relaxation when every pass is within the limit. Never throws or allocates.
  GumUpdateResult update(std::span<const Eigen::Isometry3d> motions, std::span<Vec3> positions) noexcept;

  const GumMorph& morph() const noexcept { return morph_; }
  const BorderFeasibility& feasibility() const noexcept { return feasibility_; }
  FoldRelaxer& relaxer() noexcept { return relaxer_; }
  /// The scan border vertices that tooth t's release moves (empty without a release).
  std::span<const int> released_border(int t) const noexcept { return morph_.release_border(t); }

 private:
  GumDeformer(const Mesh& arch, const ArchParts& parts, GumWeights weights, const GumDeformerOptions& options,
              std::span<const char> border_flags);
  GumMorph morph_;
  BorderFeasibility feasibility_;
  FoldRelaxer relaxer_;
  double ramp_ = 0.1;
  std::vector<Vec3> rest_;                ///< arch positions (mm), for the cut edge's shift
  std::vector<ReleasedBorder> released_;  ///< capacity: one per tooth
};

}  // namespace orthoset
