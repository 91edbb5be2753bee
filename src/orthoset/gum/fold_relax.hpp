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
// Since gum8 the relaxed patches are checked for gum faces crossing the gum next to them (a fold's sheets
// pushed over each other: whole-arch combinations, 306 crossing pairs in 9 of 70 on the sample scans); those
// are untangled (untangle()): umbrella half-steps each followed by the same projection, so no face flips.
// Since gum11 the untangle is a line search over passes that alternate those sweeps with sweeps that push
// the faces of each crossing pair apart (each back to the side of the other it had at rest); a pass is kept
// only when it leaves fewer crossing pairs, and within a pass the state with no flip and the fewest
// crossings is kept (docs/gum.md, round 11: the bucco-lingual scissor on t3ds-01EDMPPZ-upper, 217 -> 0).
//
// Cost: every update counts the flipped faces among the watched ones (where the weights fall: near a fixed
// border, and since gum7 elsewhere too, with a smaller safety factor) that its motions could fold
// (faces_to_check: the update's largest displacement and rotation give the cut-off; blocks of faces that no
// moved tooth moves are skipped; in parallel) and relaxes only where one flipped (bounded by
// max_vertex_updates). Measured: 1.2-1.5 ms at 2 threads on the 392k-vertex bench arch (docs/gum.md, gum7).
// Preallocated scratch: relax() never allocates or throws; it is not reentrant (one FoldRelaxer per thread).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "orthoset/gum/gum_morph.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct FoldRelaxOptions {
  /// mm; gum faces with a free corner this close to a fixed scan border (<= 0: every face) are "near" it
  double watch_distance = 6.5;
  /// 1/mm; faces across which the teeth's translation weights change by at least this much per mm (summed
  /// over the teeth) are watched; an update checks those its motions could fold (faces_to_check)
  double watch_gradient = 0.05;
  double watch_safety = 1.5;  ///< the fold bound of faces_to_check is divided by this near a fixed border ...
  /// ... and by this elsewhere (0: faces away from a fixed border are not watched, gum6's default). 1 since
  /// gum7: t3ds-01A6HAN6-upper folds single faces 1 mm from a moved margin, far from any border (docs/gum.md)
  double far_watch_safety = 1.0;
  int iterations = 8;      ///< sweeps over the patch per round
  int max_rounds = 6;      ///< the patch grows by one ring per round while a face in it is flipped
  double min_area = 0.05;  ///< a relaxed vertex's faces keep at least this share of their rest area ...
  double squeezed_min_area = 0.01;  ///< ... or, where that fails (a band squeezed to a tenth), this share
  int max_flipped_faces = 200;      ///< more flipped faces than this are not relaxed (a fold that large is
                                    ///< forced, border_feasibility.hpp), only reported
  long max_vertex_updates = 20000;  ///< work bound per update (vertex relaxations): a forced fold stays cheap
  /// work bound of untangle(): a region of more free gum vertices is not checked for crossings (-1; a border
  /// release on a densely split arch: tens of thousands)
  long max_untangle_vertices = 5000;
  /// passes of untangle()'s line search (alternating smoothing and pushing crossing faces apart); it stops
  /// early once no crossing is left or two passes in a row left no fewer
  int untangle_passes = 12;
  /// projection-only sweeps closing each round of an untangle pass (so the state it measures has no flip)
  int untangle_projections = 8;
  double separation_gap = 0.01;  ///< mm; a pushed face ends this far on its rest side of the other's plane
  /// work bound of one untangle pass (vertex relaxations)
  long max_untangle_updates = 200000;
  /// the arch's scan_border_flags when already computed (gum_morph.hpp); empty = computed here
  std::span<const char> border_flags = {};
};

struct FoldRelaxResult {
  int checked_faces = 0;   ///< watched faces that this update's motions could fold (the ones checked)
  int flipped_before = 0;  ///< checked gum faces flipped by the morph (normal turned > 90°)
  int flipped_after = 0;   ///< checked gum faces flipped after the relaxation
  int patches = 0;   ///< patches tried: all folds at once, then (where that left a fold) one per flipped face
  int resolved = 0;  ///< patches left without a flipped face (the others got the morph's positions back)
  int relaxed_vertices = 0;          ///< free gum vertices moved
  int crossings_after = 0;           ///< gum face pairs near the relaxed patches still crossing (untangle)
  bool crossings_unchecked = false;  ///< the relaxed patches exceeded max_untangle_vertices: not checked
};

class FoldRelaxer {
 public:
  /// `weights` names the free gum vertices (the only ones relaxed, scan border excluded) and gives the
  /// weights whose gradient selects the watched faces. Throws InvalidInput when `parts` do not belong to
  /// `arch` or the options are out of range. O(V + F).
  FoldRelaxer(const Mesh& arch, const ArchParts& parts, const GumWeights& weights,
              const FoldRelaxOptions& options = {});

  /// Relaxes the folded faces of `positions` (the morph of the arch for `motions`, one per tooth in ArchParts
  /// order; one position per vertex) in place. A size mismatch leaves them untouched and returns an empty
  /// result. Never throws or allocates.
  FoldRelaxResult relax(std::span<const Eigen::Isometry3d> motions, std::span<Vec3> positions) noexcept;
  /// How many of the watched faces `motions` could fold (and so are checked): those moved by a moved tooth,
  /// with weight gradient sum G and distance r to the centres of their teeth with G (a + b r) >= (1 - b) / s,
  /// a the largest displacement of a moved tooth's margin centre, b the largest |R - I| (a face folds only
  /// where the displacement gradient reaches 1) and s the face's safety (watch_safety near a fixed border,
  /// far_watch_safety elsewhere). O(W), blocks of faces that no moved tooth moves skipped.
  size_t faces_to_check(std::span<const Eigen::Isometry3d> motions) noexcept;
  /// Where the gum faces of `vertices` (arch vertex indices; only free gum vertices off the border count)
  /// cross another face near them, relaxes them as a fold is relaxed: up to untangle_passes passes, each a
  /// patch seeded by the corners of the crossing faces and grown by a ring per round, its sweeps alternately
  /// (pass by pass) halfway to the neighbours' mean or pushing each crossing pair's faces apart (along the
  /// normal of one, to the side of it the other had at rest), each round closed by untangle_projections
  /// projections so no face flips. A pass keeps the round with no flip and the fewest crossings, and is kept
  /// only if it leaves fewer crossing pairs among the vertices moved so far (else they get their positions
  /// back). Returns the crossing face pairs left among them. GumDeformer runs it over a released tooth's gum,
  /// where the border release can press the gum over itself without flipping a face. Never throws or
  /// allocates; O(passes x rounds x (F + patch faces x faces near them)).
  int untangle(std::span<const int> vertices, std::span<Vec3> positions) noexcept;

  int num_watched_faces() const noexcept { return static_cast<int>(watched_.size()); }

 private:
  bool flipped(std::span<const Vec3> p, int f) const noexcept;
  bool set_motions(std::span<const Eigen::Isometry3d> motions) noexcept;
  bool risky(size_t i) const noexcept;
  std::pair<int, int> count_flipped(std::span<const Vec3> p) noexcept;  ///< checked, flipped
  void fix_vertex(std::span<Vec3> p, int v, double min_area) const noexcept;
  /// How a patch is relaxed: kUnflip projects its vertices until no face is flipped; kUntangle (untangle())
  /// also smooths each sweep and counts the patch resolved only once it crosses no face near it either;
  /// kSeparate (untangle()) pushes crossing faces apart each sweep instead of smoothing. Both untangle modes
  /// close each round with projections and keep the round with no flip and the fewest crossings.
  enum class PatchMode { kUnflip, kUntangle, kSeparate };
  bool relax_patch(std::span<Vec3> positions, int seed, double min_area, long& budget,
                   std::span<const int> seed_vertices = {}, PatchMode mode = PatchMode::kUnflip) noexcept;
  int patch_intersections(std::span<const Vec3> p) noexcept;
  void push_apart(std::span<Vec3> p) noexcept;
  void set_region(std::span<const int> vertices) noexcept;
  void mark_patch_faces() noexcept;
  FoldRelaxOptions options_;
  std::vector<Face> faces_;        ///< the arch's faces
  std::vector<Vec3> rest_normal_;  ///< per face (gum faces only; zero otherwise)
  std::vector<Vec3> rest_;         ///< per vertex: the arch's positions (mm)
  std::vector<int> watched_;       ///< gum faces that a motion could fold (index order)
  struct WatchedFace {
    Face face;
    std::array<float, 3> normal;  ///< rest unit normal
    float risk, far;              ///< as watched_risk_, watched_far_
  };
  std::vector<WatchedFace> watched_data_;  ///< the watched faces' data in one stream (the per-update pass)
  static constexpr size_t kBlock = 256;
  struct Block {
    float risk = 0, far = 0;  ///< the largest of its faces'
    std::uint64_t teeth = 0;  ///< the teeth whose motion moves one of its faces (bit per tooth)
  };
  std::vector<Block> blocks_;                 ///< watched faces kBlock at a time (index order)
  std::vector<std::uint64_t> watched_teeth_;  ///< per watched face: the teeth whose motion moves it
  std::uint64_t moved_ = 0;                   ///< the current update's moved teeth
  std::vector<char> folded_;                  ///< per watched face: flipped at the last count
  std::vector<Vec3> centre_;                  ///< per tooth: its margin's centre (mm)
  double shift_ = 0, turn_ = 0, limit_ = 1;   ///< the current update's a, b and (1 - b) / watch_safety
  std::vector<char> movable_;                 ///< per vertex: a free gum vertex off the scan border
  std::vector<int> vf_offset_, vf_;           ///< per movable vertex: its gum faces
  std::vector<int> vv_offset_, vv_;           ///< per movable vertex: its neighbours
  // scratch
  std::vector<int> region_;
  std::vector<Vec3> saved_;  ///< the morph's positions of region_
  std::vector<char> in_region_, face_mark_;
  std::vector<int> marked_faces_;
  std::vector<std::pair<std::uint64_t, int>> near_cells_;  ///< (grid cell, face) near the patch, sorted
  std::vector<int> crossing_;  ///< corners of the crossing face pairs that patch_intersections found
  std::vector<int> seeds_;
  std::vector<int> relaxed_;  ///< the vertices of this update's resolved patches
  // untangle()'s line search
  std::vector<Vec3> push_;                ///< per vertex: the sum of its pushes in a kSeparate sweep
  std::vector<int> push_count_, pushed_;  ///< per vertex: how many; the vertices pushed
  std::vector<Vec3> best_;                ///< region_'s positions (a prefix) at the best round of a pass
  int best_count_ = 0;                    ///< crossing pairs of that round (to beat)
  std::vector<int> touched_;              ///< the vertices that the passes moved so far (and the seeds)
  std::vector<char> touched_mark_;        ///< per vertex: in touched_
  std::vector<Vec3> touched_saved_;       ///< touched_'s positions before the current pass
};

}  // namespace orthoset
