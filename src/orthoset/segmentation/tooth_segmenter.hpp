// The crown segmentation of one scanned arch, with every step correctable (the paper's §4.1 pipeline):
//
//   curvature (k_min) -> concave feature region -> + paint strokes -> thinning to a one-ring boundary
//   -> region growing from one seed per tooth (+ gingiva seeds on the scan's border) -> clean-up.
//
// A ToothSegmenter holds that state for one mesh. Seeds come from the user (seeded mode) or from
// auto_seed() (automatic mode, see auto_seeding.hpp). Every correction (paint stroke, undo/redo, seed
// moved/added/deleted, teeth merged/split/renumbered) re-segments incrementally: only the teeth it touches
// and the gingiva near them are flooded again.
//
// Region ids: a tooth is identified by its FDI number (seeds with the same number form one tooth, which is
// how a merge works); a seed with fdi 0 (not numbered yet) gets a provisional id 900 + its index.
#pragma once

#include <optional>
#include <tuple>
#include <vector>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/progress.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/boundary_smoothing.hpp"
#include "orthoset/segmentation/crown_shape.hpp"
#include "orthoset/segmentation/feature_region.hpp"
#include "orthoset/segmentation/paint.hpp"
#include "orthoset/segmentation/region_growing.hpp"

namespace orthoset {

struct SegmentationOptions {
  FeatureOptions feature = {0.5, 0.5, 1.5};  ///< threshold 1/mm, curvature radius mm, speck area mm²
  GrowingOptions growing = {.level_step = 0.08,
                            .wall = 1e3,
                            .concavity_weight = 0.0,
                            .tooth_free_radius = 2.5,
                            .tooth_radius = 6.0,
                            .size_slope = 0.1,
                            .euclidean_size = true};
  /// mm: tooth_free_radius for seeds a user placed at the crown's centre (seeded mode; see
  /// with_centred_seeds). The automatic seeds are not always central and keep growing.tooth_free_radius.
  double centred_seed_free_radius = 6.5;
  /// mm: SmoothingOptions::cut_keep_radius for seeds a user placed at the crown's centre (seeded mode; see
  /// with_centred_seeds): the outline cut leaves every tooth the vertices within this of its seed (of a
  /// seed with no free radius of its own: automatic seeds replayed from a case keep their labels). On the
  /// 157 real scans, seeded (docs/segmentation.md, "Seeded mode, round 13 (seg13d)"): mean tooth IoU
  /// 0.9259 -> 0.9285, with missed = 0 0.9066 -> 0.9099, missed 46 -> 44; on four samples of every 4th
  /// scan +0.0004 to +0.0041 (3 mm: smaller gains; 4 mm: less on one sample; 5 mm: -0.005). Automatic mode's
  /// second pass (set_centred_seeds) does not use it: there it cost FDI id 0.913 -> 0.888 on one sample.
  double centred_seed_keep_radius = 3.5;
  /// SmoothingOptions::cut_min_kept for seeds a user placed at the crown's centre (seeded mode and automatic
  /// mode's clicked pass; see with_centred_seeds): the cut may give up to 40 % of a tooth's flood. A small
  /// crown's flood into the gum can be half its size (20k closed upper arches, seeds 4 / 5: the lateral
  /// incisor takes 111-114 labial gum vertices through the gaps of its margin's barrier, 0.65 of it kept),
  /// and at 0.7 the cut left it whole. The seed at the crown's centre and its keep radius hold the crown.
  /// seg19c: 20k seeds 4 / 5 0.9241 / 0.9400 -> 0.9468 / 0.9617; 157 real scans, seeded 0.9387 -> 0.9396,
  /// automatic 0.9354 -> 0.9352, id 0.9576 -> 0.9581 (its numbering passes keep 0.7: there 0.6 cost FDI id
  /// 0.9576 -> 0.9455)
  /// (docs/segmentation.md, "Coarse arches, round 19 (seg19c)").
  double centred_seed_min_kept = 0.6;
  /// Seeded mode's crown shape (with_centred_seeds copies it to crown_shaped_seeds): every numbered seed a
  /// user placed (ToothSeed::free_radius < 0) with a seeded neighbour on both sides floods with
  /// crown_metrics' metric (crown_shape.hpp), so that its free area and size limit reach its type's mean
  /// depth / width times as far across the arch as along it (upper premolars 1.29-1.38, canines
  /// 1.07-1.15, molars 1.1-1.22, lower premolars 1.07-1.14; upper incisors and lower molars stay round).
  /// On the 157 real scans, seeded (docs/segmentation.md, "Seeded mode, round 14 (seg14d)"): mean tooth
  /// IoU 0.9285 -> 0.9327, missed 44 -> 24; automatic mode does not use it.
  bool centred_seed_crown_shape = true;
  bool crown_shaped_seeds = false;  ///< in effect now (off: automatic mode); read at construction too
  /// With crown_shaped_seeds: every numbered seed of the user's also keeps to its cell among its seeded
  /// neighbours along the arch (crown_cells, crown_shape.hpp; Seed::cell_scale). On the 157 real scans,
  /// seeded (docs/segmentation.md, "Seeded mode, round 15 (seg15c)"): mean tooth IoU 0.9325 -> 0.9331.
  bool crown_cells = true;
  /// With crown_shaped_seeds: a seed of the user's on a premolar or an upper molar also floods from its
  /// crown's centre (crown_centres, crown_shape.hpp; Seed::centre_vertex). On the 157 real scans, seeded
  /// (docs/segmentation.md, "Seeded misses, round 17 (seg17c)"): mean tooth IoU 0.9345 -> 0.9361, missed
  /// 13 -> 11, TSA 0.9620 -> 0.9635; with the lower premolars ("Seeded outlines, round 18 (seg18e)").
  bool crown_centres = true;
  /// mm: a numbered tooth (FDI known: seeded mode, or corrections after numbering) grows with
  /// tooth_radius = half the mean mesio-distal width of its type + this; < 0: growing.tooth_radius for
  /// every tooth. Teeth not numbered yet always use growing.tooth_radius.
  double crown_radius_margin = 1.5;
  /// mm: a numbered tooth's free radius is at most half the mean mesio-distal width of its type + this
  /// (< 0: growing.tooth_free_radius for every tooth).
  double free_radius_margin = 1.0;
  SmoothingOptions smoothing = {};
  bool boundary_walls = true;       ///< thinned feature boundary blocks the flood (else only concavity does)
  double gum_seed_clearance = 5.0;  ///< mm: border vertices nearer than this to a tooth seed seed no gingiva
  double min_gum_border = 15.0;   ///< mm: border loops shorter than this (holes in the scan) seed no gingiva
  double local_gum_radius = 8.0;  ///< mm: incremental updates re-flood the gingiva within this of a change
  double rethin_margin = 2.0;     ///< mm: a paint stroke re-thins the feature within its radius + this
  /// Vertex rings: incremental updates refine and clean the outlines on the re-flooded area plus twice
  /// this, and keep the result on the area plus this (the outermost rings, cut off from the outlines
  /// around them, are not a full run's; see finish).
  int outline_context_rings = 4;
  /// Vertex rings: incremental updates redo the outline cut on the rings it can move around a change plus
  /// this, and keep it on the first (see finish).
  int cut_context_rings = 10;
  /// Incremental updates widen the re-cut area where the cut changed the two rings beyond what it keeps
  /// (the outline moved farther than the rings it was given) and cut again, at most this many times; not
  /// where a full run cuts on a wider band (SmoothingOptions::cut_band: edges under cut_band / cut_rings,
  /// 0.5 mm), whose outlines the narrow incremental cut does not give (widening would spread its own).
  int cut_widen_rounds = 2;
  /// Incremental updates widen the re-flooded area until the flood equals a full run's (the teeth and
  /// gingiva next to it that a full run would change are flooded again too; see regrow_regions). Off: the
  /// touched teeth and the gingiva within local_gum_radius only (about half the time for a seed move at
  /// 213k faces; a seed move then differs from a full run's flood in up to ~1 % of the vertices).
  bool exact_flood = false;
  ProgressCallback progress = {};
};

/// The options for seeds placed at the crowns' centres (seeded mode, `--seeds`/`--seeds-from-labels`):
/// barriers are ignored within centred_seed_free_radius of a seed, and the outline cut keeps every
/// tooth's vertices within centred_seed_keep_radius of its seed.
inline SegmentationOptions with_centred_seeds(SegmentationOptions o) {
  o.growing.tooth_free_radius = o.centred_seed_free_radius;
  o.smoothing.cut_keep_radius = o.centred_seed_keep_radius;
  o.smoothing.cut_min_kept = o.centred_seed_min_kept;
  o.crown_shaped_seeds = o.centred_seed_crown_shape;
  return o;
}

struct ToothSeed {
  int vertex = -1;  ///< seed vertex
  int fdi = 0;      ///< FDI number, 0 = not numbered yet
  /// mm: this seed's free radius (GrowingOptions::tooth_free_radius) is at most this; < 0: no limit of its
  /// own (the options' value, capped by its number's crown width)
  double free_radius = -1;
  /// mm: caps the free radius as free_radius does, but the seed stays one a user placed (crown shape,
  /// the cut's keep radius): automatic mode's clicked seeds keep their free disk on the region they were
  /// placed in (AutomaticOptions::reseed_as_clicked); < 0: no cap
  double free_cap = -1;
  friend bool operator==(const ToothSeed&, const ToothSeed&) = default;
};

class ToothSegmenter {
 public:
  /// Computes topology, curvature, the feature region and its thinning. Throws InvalidInput for an empty
  /// mesh. Keeps a copy of the mesh.
  explicit ToothSegmenter(Mesh mesh, SegmentationOptions options = {});
  ToothSegmenter(const ToothSegmenter&) = delete;
  ToothSegmenter& operator=(const ToothSegmenter&) = delete;

  // --- seeds (each call re-segments) -----------------------------------------------------------------
  /// Replaces all seeds and segments from scratch. Throws InvalidInput on a vertex out of range.
  void set_seeds(std::vector<ToothSeed> seeds);
  const std::vector<ToothSeed>& seeds() const noexcept { return seeds_; }
  /// set_seeds for seeds at the crowns' centres: from now on every tooth grows with
  /// options().centred_seed_free_radius as its free radius (as with_centred_seeds; the corrections that
  /// follow too). Automatic mode uses it to regrow from the centres of the teeth its first pass grew.
  void set_centred_seeds(std::vector<ToothSeed> seeds);
  /// set_seeds with the free radius the segmenter was constructed with again (undoes set_centred_seeds):
  /// the first pass of an automatic run on a segmenter that has already run one.
  void set_uncentred_seeds(std::vector<ToothSeed> seeds);
  /// set_seeds for seeds a user would click, one per tooth at its crown's centre, numbered: from now on
  /// the segmenter runs with seeded mode's options (with_centred_seeds: free radius, the cut's keep
  /// radius, crown shapes; the corrections that follow too), as if constructed with them. Automatic mode's
  /// last pass (AutomaticOptions::reseed_as_clicked).
  void set_clicked_seeds(std::vector<ToothSeed> seeds);
  /// set_uncentred_seeds with the coarse outline cut (the flood's barrier, no contact rule) even on a fine
  /// mesh (SmoothingOptions::cut_fine_below). Automatic mode's first pass, whose outlines only place and size
  /// the second pass's seeds: their free radius is sized by the distance to the first pass's gingiva,
  /// which the fine cut moves at the papillae (docs/segmentation.md, "Fine-mesh cut, round 12 (seg12a)").
  void set_seeds_with_coarse_cut(std::vector<ToothSeed> seeds);

  // --- corrections (incremental) ----------------------------------------------------------------------
  void move_seed(int seed_index, int vertex);
  /// Adds a seed (a new tooth unless `fdi` is already used, then it joins that tooth). Returns its index.
  int add_seed(int vertex, int fdi = 0);
  void delete_seed(int seed_index);
  /// Deletes every seed of tooth `fdi` (the tooth becomes gingiva or goes to its neighbours).
  void delete_tooth(int fdi);
  /// Tooth `absorbed` becomes part of tooth `kept`.
  void merge_teeth(int kept, int absorbed);
  /// Splits tooth `fdi` into two grown from vertex_a (keeps `fdi`) and vertex_b (gets `new_fdi`).
  void split_tooth(int fdi, int vertex_a, int vertex_b, int new_fdi = 0);
  /// Gives tooth `old_fdi` (the seeds numbered so, or the seed whose provisional id it is) the number
  /// `new_fdi`. The number sets the tooth's size limit, free radius, crown shape and cell (and its
  /// neighbours' cells): where any seed's growth changes (same_growth) or `new_fdi` is another tooth's
  /// (which joins them), the tooth is grown again, so that the result is a full run's with the new
  /// numbers; else only the labels change.
  void renumber(int old_fdi, int new_fdi);
  /// renumber's labels only, never re-growing: for automatic numbering, which passes through temporary
  /// numbers (the result is then not a full run's where a number changes how a tooth grows).
  void relabel(int old_fdi, int new_fdi);

  // --- paint (incremental) ----------------------------------------------------------------------------
  /// A stroke repairs the detection: painted-in vertices become walls that no tooth crosses, not even
  /// within its seed's free radius (so a groove drawn where the scan smoothed it away stops a tooth that
  /// flooded the gum or its neighbour, and a groove drawn across a crown cuts it); erased vertices lose
  /// their wall, detected or painted (only their concavity is left, so erasing a false groove lets the
  /// tooth flood on, and erasing near a real groove does not open the crown to the gum). Painting over a
  /// detected groove confirms it as a painted wall.
  void paint(const PaintStroke& stroke);
  bool undo_paint();
  bool redo_paint();
  const std::vector<PaintStroke>& strokes() const noexcept { return painter_.strokes(); }

  // --- results ----------------------------------------------------------------------------------------
  /// FDI per vertex (0 = gingiva; a tooth not numbered yet carries its provisional id 900 + seed index).
  const std::vector<int>& labels() const noexcept { return labels_; }
  /// Teeth3DS labels: FDI and instances 1..n in ascending FDI order.
  ToothLabels tooth_labels(Jaw jaw = Jaw::kUnknown) const;
  /// The labels a full run (set_seeds) gives for the seeds, options and feature boundary in effect now,
  /// without changing the segmenter: what every incremental correction is meant to give. O(a full run).
  std::vector<int> full_run_labels() const;
  const std::vector<char>& feature_region() const noexcept { return painter_.region(); }
  const std::vector<char>& boundary() const noexcept { return boundary_; }
  const Mesh& mesh() const noexcept { return mesh_; }
  const MeshTopology& topology() const noexcept { return topo_; }
  const Curvature& curvature() const noexcept { return curvature_; }
  const SegmentationOptions& options() const noexcept { return options_; }

 private:
  int region_id(int seed_index) const;
  /// The seeds the flood grows from (teeth first, in the order of seeds_, then the gingiva's).
  /// `incremental`: the crown centres from centre_state_ (only those whose inputs changed are found
  /// again; the same seeds), else from scratch (full_run_labels, the reference of the incremental paths).
  std::vector<Seed> growth_seeds(bool incremental = true) const;
  /// Lists vertices whose barrier changed for the crown centres' state (centre_state_).
  void note_barrier_changed(std::span<const int> vertices);
  /// Of growth_seeds' `seeds`, those whose cut keeps smoothing.cut_keep_radius around them: the seeds with
  /// no free radius of their own (placed by the user; the automatic seeds a case recorded carry theirs).
  std::vector<Seed> kept_seeds(const std::vector<Seed>& seeds) const;
  /// Re-thins around `stroke` (everywhere without one) and updates the barrier; changed_barrier_ = the
  /// vertices whose barrier changed (stroke only).
  void rethin_and_barrier(const PaintStroke* stroke);
  double barrier_at(size_t v) const;  // the flood barrier of vertex v (1/mm; walls, paint)
  /// After a stroke, undo or redo: re-segments the teeth next to a changed barrier and the gingiva near it.
  void resegment_after_paint();
  void full_segment();
  /// Re-floods teeth `touched` (and those whose crown shape changed) and the gingiva within
  /// local_gum_radius of `centres`; `barrier_changed`: the vertices whose barrier changed (a stroke), where
  /// the outline cut is redone too.
  void local_segment(const std::vector<int>& touched, const std::vector<Vec3>& centres,
                     std::span<const int> barrier_changed = {});
  /// Labels from the flood, refined and cleaned; with a `region`, only there (incremental updates), and the
  /// cut redone where the labels before it changed or the barrier did (`barrier_changed`: the cut weighs it),
  /// followed there, on a fine mesh (cut_concavity_ not empty), by the contact rules a full run's cut applies
  /// (refine_contacts, settle_contacts_on_planes), so that the result is a full run's there too.
  /// `region_open_from`: the vertices of `region` before this index have all their neighbours in it (its
  /// rings are grown from there on).
  void finish(const std::vector<Seed>& seeds, std::span<const int> region = {},
              std::span<const int> barrier_changed = {}, size_t region_open_from = 0);
  /// A full run's outline steps on the flood's labels `flood`: `precut` = refined and cleaned, `cut` = then
  /// cut, `labels` = then the contact rules (fine mesh) and tidied.
  void full_outlines(const std::vector<Seed>& seeds, const std::vector<int>& flood, std::vector<int>& precut,
                     std::vector<int>& cut, std::vector<int>& labels) const;

  Mesh mesh_;
  SegmentationOptions options_;
  double uncentred_free_radius_ = 0;    ///< mm: options_.growing.tooth_free_radius as constructed
  Vec3 occlusal_axis_ = Vec3::UnitZ();  ///< least_spread_axis (with crown_shaped_seeds only)
  MeshTopology topo_;
  Curvature curvature_;
  std::vector<char> detected_;
  FeaturePainter painter_;
  std::vector<char> boundary_;
  std::vector<double> thin_priority_;  ///< thinning order: k_min, painted-in vertices last
  std::vector<double> barrier_;
  std::vector<double> cut_concavity_;  ///< the cut's own (cut_concavity; empty on a coarse mesh)
  double median_edge_ = 0;             ///< mm: median_edge_length of the mesh, for the incremental plane rule
  std::vector<int> border_;            ///< vertices on the scan's open border
  std::vector<ToothSeed> seeds_;
  /// crown_centres' state (growth_seeds): a seed change finds the centres of the seeds it changed only.
  mutable CrownCentreState centre_state_;
  GrowthState growth_;
  std::vector<int> labels_;
  std::vector<int> precut_;  ///< labels before the outline cut (refined, cleaned): what a change re-cuts from
  /// Labels after the outline cut, before the contact rules and the tidying: the context of a change's
  /// local cut (a full run cuts before any contact rule; docs/segmentation.md, "Free disks, round 18").
  std::vector<int> cut_;
  std::vector<char> mark_;  ///< work flags, all zero between calls
  std::vector<char> mask_;  ///< local_segment's re-flooded area and rethin's ball: all zero between calls
  std::vector<int> changed_barrier_;
  std::vector<int> stroke_ball_;   ///< the last stroke's re-thinned ball (rethin_and_barrier), ascending
  std::vector<int> flooded_;       ///< the free vertices of the stroke's floods (local_segment, in_stroke_)
  bool in_stroke_ = false;         ///< paint() is re-segmenting (local_segment records flooded_)
  std::vector<Seed> flood_seeds_;  ///< the seeds growth_ was flooded from

  /// What one stroke changed (vertex, before, after) in the state a stroke touches, so that undo and redo
  /// give back exactly the state before / after it. A seed operation drops the segmentation's part of
  /// every edit and keeps the feature's (undo and redo then give back the feature exactly and re-segment
  /// where its barrier changed).
  template <class T>
  using Changes = std::vector<std::tuple<int, T, T>>;
  struct PaintEdit {
    bool segmentation = true;  ///< false: a seed changed since, only the feature's part is kept
    Changes<char> boundary;
    Changes<double> priority, barrier, level, dist;
    Changes<int> growth_labels, origin, labels, precut, cut;
  };
  struct StateCopy {  ///< the arrays a stroke changes, copied before it (reused between strokes)
    std::vector<char> boundary;
    std::vector<double> priority, barrier, level, dist;
    std::vector<int> growth_labels, origin, labels, precut, cut;
  };
  /// Copies the state into before_ unless the copy is still equal to it (before_valid_).
  void copy_state();
  /// The edit from before_ to the state (sorts flooded_).
  PaintEdit diff_state();
  /// Applies an edit's after (or before) values to before_, which keeps it equal to the state that
  /// restore(edit, after) gives (drops the copy where an array changed size).
  void copy_edit(const PaintEdit& edit, bool after);
  void restore(const PaintEdit& edit, bool after);
  void forget_paint_edits();
  enum class Replay { kUndo, kRedo };
  /// Undo or redo of the last / next stroke: exact from its edit while no seed changed, else the feature
  /// exact and the segmentation re-segmented where the barrier changed.
  bool replay_paint(Replay direction);
  StateCopy before_;
  bool before_valid_ = false;  ///< before_ equals the state (every stroke, undo and redo keep it so)
  std::vector<PaintEdit> undo_edits_, redo_edits_;
};

}  // namespace orthoset
