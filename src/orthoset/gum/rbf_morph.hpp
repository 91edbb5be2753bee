// The seed paper's gum morph (Yau et al. 2010, §4.2): radial-basis-function interpolation of the
// anchor displacements.
//
// Every margin vertex q_i of tooth S is an anchor that moves with its tooth, q'_i = M_S q_i; the gum
// follows the RBF warp E(x) = x + sum_i w_i phi(|x - q_i|) that interpolates these displacements. The
// paper's W = ((1-t)I + tE)(R x + tT) blends the rigid motion with E along a parameter t; here the gum
// takes the full warp (t = 1: the anchors land on the moved tooth), and in-between stages are other
// poses. The border of an open scan carries fixed anchors (zero displacement) where it lies within the
// kernel's support of a tooth, so the cut edge stays put; gum beyond the support of every anchor is
// fixed by construction. Where an intra-oral scan is cut close to a margin (1-4 mm), a fixed border
// leaves too little gum to take a 3 mm move and it folds (docs/gum.md): with `border_follow_distance`
// the border anchors within that distance of a margin follow the tooth in part instead (1 at the margin,
// smoothstep to 0 at the distance), and those border vertices move; the rest of the border stays fixed.
// With the border fixed, each tooth's *border release* is precomputed as well (border_release_distance): the
// change of that tooth's weights when the border near its margin follows it in the same way, for that tooth
// alone. It is applied only to a move that the fixed border cannot take (gum_deformer.hpp), so every other
// move keeps the border bit-exact. Same factorisation, one more solve, evaluated in the same pass as the
// weights.
//
// Kernel: compactly supported Wendland functions (positive definite in R^3, so no polynomial part;
// the interpolation matrix is sparse and the effect of a tooth ends at `support_radius`). C2 is the
// default; docs/gum.md compares it with C4 and with other radii on flips and dihedral change.
//
// Cost: precompute O(A log A) for the sparse factorisation of the anchor matrix (A anchors) plus
// O(V k) for the weights (k anchors within the support of a vertex); see gum_morph.hpp for updates.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "orthoset/gum/gum_morph.hpp"
#include "orthoset/mesh/progress.hpp"

namespace orthoset {

enum class RbfKernel {
  kWendlandC2,  ///< phi(r) = (1 - r/h)^4 (4 r/h + 1)
  kWendlandC4,  ///< phi(r) = (1 - r/h)^6 (35 (r/h)^2 + 18 r/h + 3) / 3
};

/// An interior anchor with a prescribed blend of tooth motions: it moves by sum_k weight[k] (M_tooth[k] - I)
/// (a tooth index of -1 or a weight of 0 is unused). The default set-up puts them on the crown parts that the
/// papilla widening hands to the gum and between a margin and a close scan border (blend_anchors.hpp).
struct BlendAnchor {
  int vertex = -1;                      ///< arch vertex (a gum vertex)
  std::array<int, 2> tooth = {-1, -1};  ///< indices into ArchParts::teeth
  std::array<double, 2> weight = {0.0, 0.0};
  double spacing =
      0.0;  ///< mm; kept only this far from other anchors (0 = RbfMorphOptions::blend_anchor_spacing)
  /// mm; a border anchor's distance to the scan border (its weight is the straight fall d_B / (d_B + d_T)
  /// from the margin to the border); 0 for the others
  double border_distance = 0.0;
};

struct RbfMorphOptions {
  RbfKernel kernel = RbfKernel::kWendlandC2;
  double support_radius = 8.0;     ///< mm; gum farther than this from every tooth margin does not move
  double anchor_spacing = 0.4;     ///< mm; margin and border anchors are thinned to at least this spacing
  double regularization = 1e-9;    ///< added to the anchor matrix diagonal (relative to phi(0) = 1)
  double weight_tolerance = 1e-5;  ///< mm; see sparsify_weights
  /// mm; scan border closer than this to a tooth margin follows that tooth in part (1 at the margin, a
  /// smoothstep down to 0 at this distance; distances beyond support_radius count as beyond it) instead of
  /// staying fixed; 0 = the whole border is fixed
  double border_follow_distance = 0.0;
  /// interior anchors with prescribed blends (empty = none); one is kept when no margin anchor and no kept
  /// blend anchor lies closer than its spacing (BlendAnchor::spacing, else blend_anchor_spacing, mm). The gum
  /// within support_radius of a kept one moves too.
  std::vector<BlendAnchor> blend_anchors = {};
  double blend_anchor_spacing = 1.0;
  /// mm; with the border fixed, each tooth's border release is precomputed too (GumWeights::release_*,
  /// applied only to a move the fixed border cannot take: gum_deformer.hpp): the change of the tooth's
  /// weights when the fixed border anchors within this distance of its margin follow it by 1 - smoothstep(d /
  /// D) (as border following, for that tooth alone) and its border blend anchors fall straight from the
  /// margin to the followed border. 0 = no release; a distance above support_radius counts as support_radius
  double border_release_distance = 6.0;
  /// the arch's scan_border_flags when already computed (they are shared by the set-up steps); empty = here
  std::span<const char> border_flags = {};
  ProgressCallback progress = {};
};

/// Blend weights of the RBF morph. Throws InvalidInput when `parts` do not belong to `arch` or the
/// options are out of range, Error when the anchor matrix cannot be factorised.
GumWeights rbf_gum_weights(const Mesh& arch, const ArchParts& parts, const RbfMorphOptions& options = {});

/// Value of the kernel at distance r (mm) for support h (mm); 0 for r >= h.
double rbf_kernel(RbfKernel kernel, double r, double h) noexcept;

}  // namespace orthoset
