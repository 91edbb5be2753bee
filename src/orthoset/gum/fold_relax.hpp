// A local, per-update repair of gum faces that the morph folded.
//
// Why (docs/gum.md, "Close-cut scans with the border fixed (gum6)"): where an intra-oral scan is cut 1-4 mm
// from a molar's margin, the gum between the moving margin and the fixed border must fall from the tooth's
// motion to none within that band. The morph's weights fall smoothly but not evenly, and a 3 mm move that
// squeezes the band without passing the border still folded a few faces on the close-cut scans (faces up to
// 1.6 mm across there). Each flipped face seeds a patch: its free corners are moved into the kernel of their
// faces (the positions where each of their faces keeps its rest orientation with a share of its rest area:
// one linear constraint per face, the most violated projected out, Gauss-Seidel over the patch), and the
// patch grows by one ring while a face in it is flipped. Only free gum vertices move; tooth vertices (margins
// included) and the scan border never do, so the seam and the border stay exact. A patch that stays folded
// (the margin passes the border: border_feasibility.hpp; no surface with that border and margin avoids the
// fold) gets the morph's positions back. All folds are relaxed as one patch first; where that leaves a fold,
// each flipped face gets its own patch, so a forced fold does not keep the others. Tried first and dropped:
// umbrella (Tutte) sweeps of positions, tangential umbrella sweeps and displacement averaging: on these
// coarse meshes they fold the first ring next to the moved margin (docs/gum.md).
//
// Cost: every update counts the flipped watched faces (the faces across which a tooth's weight falls steeply
// enough to fold under a clinical move; in parallel, O(W)) and relaxes only where one flipped (bounded by
// max_vertex_updates). Preallocated scratch: relax() never allocates or throws; it is not reentrant (one
// FoldRelaxer per thread).
#pragma once

#include <span>
#include <vector>

#include "orthoset/gum/gum_morph.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct FoldRelaxOptions {
  /// 1/mm; a gum face is checked after every update when some tooth's translation weight changes across it by
  /// at least this much per mm (a face flips under a translation t only when t . grad w < -1; with the
  /// rotation part of a 20° turn, 0.1 /mm leaves faces that a move of up to 6.5 mm cannot fold unchecked)
  double watch_gradient = 0.1;
  int iterations = 8;      ///< sweeps over the patch per round
  int max_rounds = 6;      ///< the patch grows by one ring per round while a face in it is flipped
  double min_area = 0.05;  ///< a relaxed vertex's faces keep at least this share of their rest area ...
  double squeezed_min_area = 0.01;  ///< ... or, where that fails (a band squeezed to a tenth), this share
  long max_vertex_updates =
      200000;  ///< work bound per update (vertex relaxations), so a forced fold stays cheap
};

struct FoldRelaxResult {
  int flipped_before = 0;  ///< watched gum faces flipped by the morph (normal turned > 90°)
  int flipped_after = 0;   ///< watched gum faces flipped after the relaxation
  int patches = 0;         ///< patches tried (one per flipped face not undone by an earlier patch)
  int resolved = 0;  ///< patches left without a flipped face (the others got the morph's positions back)
  int relaxed_vertices = 0;  ///< free gum vertices moved
};

class FoldRelaxer {
 public:
  /// `weights` names the free gum vertices (the only ones relaxed, scan border excluded) and gives the
  /// weights whose gradient selects the watched faces. Throws InvalidInput when `parts` do not belong to
  /// `arch` or the options are out of range. O(V + F).
  FoldRelaxer(const Mesh& arch, const ArchParts& parts, const GumWeights& weights,
              const FoldRelaxOptions& options = {});

  /// Relaxes the folded faces of `positions` (a morph of the arch, one entry per vertex) in place. A size
  /// mismatch leaves them untouched and returns an empty result. Never throws or allocates.
  FoldRelaxResult relax(std::span<Vec3> positions) noexcept;

  int num_watched_faces() const noexcept { return static_cast<int>(watched_.size()); }

 private:
  bool flipped(std::span<const Vec3> p, int f) const noexcept;
  int count_flipped(std::span<const Vec3> p) const noexcept;
  void fix_vertex(std::span<Vec3> p, int v, double min_area) const noexcept;
  bool relax_patch(std::span<Vec3> positions, int seed, double min_area, long& budget) noexcept;
  FoldRelaxOptions options_;
  std::vector<Face> faces_;          ///< the arch's faces
  std::vector<Vec3> rest_normal_;    ///< per face (gum faces only; zero otherwise)
  std::vector<int> watched_;         ///< gum faces checked after every update
  std::vector<char> movable_;        ///< per vertex: a free gum vertex off the scan border
  std::vector<int> vf_offset_, vf_;  ///< per movable vertex: its gum faces
  std::vector<int> vv_offset_, vv_;  ///< per movable vertex: its neighbours
  // scratch
  std::vector<int> region_;
  std::vector<Vec3> saved_;  ///< the morph's positions of region_
  std::vector<char> in_region_, face_mark_;
  std::vector<int> marked_faces_;
};

}  // namespace orthoset
