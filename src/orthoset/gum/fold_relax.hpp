// A local, per-update repair of gum faces that the morph folded next to a fixed scan border.
//
// Why (docs/gum.md, "Close-cut scans with the border fixed (gum6)"): where an intra-oral scan is cut 1-4 mm
// from a molar's margin, the gum between the moving margin and the fixed border must fall from the tooth's
// motion to none within that band. The morph's weights fall smoothly but not evenly, and a 3 mm move that
// compresses the band without passing the border still folds a few faces (measured on the close-cut scans).
// A fold of a surface patch whose edge is held is undone by Tutte-style relaxation: each free vertex of the
// patch moved to the mean of its neighbours (Gauss-Seidel sweeps), the patch grown by one ring while faces
// in it stay flipped. Only vertices of flipped faces and their rings move; tooth vertices (margins) and the
// scan border never do, so the seam and the border stay exact. When the margin passes the border
// (move_feasibility in border_feasibility.hpp), no surface with that border avoids the fold and the faces
// stay flipped (reported).
//
// Cost: every update checks the watched faces (gum faces with a free corner near a fixed border: O(W)), and
// relaxes only where one flipped (O(rounds x iterations x region)). Preallocated scratch: relax() never
// allocates or throws; it is not reentrant (one FoldRelaxer per thread).
#pragma once

#include <span>
#include <vector>

#include "orthoset/gum/gum_morph.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct FoldRelaxOptions {
  double watch_distance = 6.0;  ///< mm; gum faces with a free corner this close to a fixed scan border are
                                ///< checked after every update (<= 0: every gum face with a free corner)
  int iterations = 8;           ///< Gauss-Seidel umbrella sweeps per round
  int max_rounds = 6;      ///< the relaxed patch grows by one ring per round while a face in it is flipped
  double min_area = 0.05;  ///< a relaxed vertex's faces keep at least this share of their rest area
  bool restore_unresolved = true;  ///< a patch left with a flipped face gets the morph's positions back
};

struct FoldRelaxResult {
  int flipped_before = 0;    ///< watched gum faces flipped by the morph (normal turned > 90°)
  int flipped_after = 0;     ///< flipped faces left after the relaxation (watched or in the patch)
  int relaxed_vertices = 0;  ///< free gum vertices moved
  int rounds = 0;            ///< rounds run (0 when nothing was flipped)
};

class FoldRelaxer {
 public:
  /// `weights` names the free gum vertices (the only ones relaxed, scan border excluded). Throws
  /// InvalidInput when `parts` do not belong to `arch`. O(V + F).
  FoldRelaxer(const Mesh& arch, const ArchParts& parts, const GumWeights& weights,
              const FoldRelaxOptions& options = {});

  /// Relaxes the folded faces of `positions` (a morph of the arch, one entry per vertex) in place. A size
  /// mismatch leaves them untouched and returns an empty result. Never throws or allocates.
  FoldRelaxResult relax(std::span<Vec3> positions) noexcept;

  int num_watched_faces() const noexcept { return static_cast<int>(watched_.size()); }

 private:
  bool flipped(std::span<const Vec3> p, int f) const noexcept;
  void fix_vertex(std::span<Vec3> p, int v) const noexcept;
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
