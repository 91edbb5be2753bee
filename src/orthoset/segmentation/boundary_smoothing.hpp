// Where the outlines of a grown labelling settle, and their clean-up, so that each tooth outline is one
// clean closed loop along its groove:
//
// 1. Refinement (refine_outlines): a band around every outline is flooded again from its edges.
// 2. Islands: every connected piece of a label that holds none of that label's seeds is handed to the
//    label that surrounds it most (repeated until stable), so each tooth is one connected patch and the
//    gingiva has no specks inside a crown.
// 3. Smoothing: a vertex whose neighbours are in strict majority of another label takes that label
//    (`iterations` sweeps; seeds never change).
// 4. Cut along the groove (smooth_outlines): each tooth's outline becomes the cheapest closed cut near it
//    (a minimum s-t cut weighted by concavity: a discrete geodesic active contour). In a full run on a fine
//    mesh (see SmoothingOptions::cut_fine_below) each contact vertex between two crowns then goes to the
//    crown whose surface it continues (refine_contacts, contact_refinement.hpp), and then to the crown whose
//    plane it lies on where the two crowns' faces face each other (settle_contacts_on_planes; on a very
//    fine mesh repeated until it changes nothing: settle_contacts_until_stable), and at the papillae each
//    crown vertex whose normal faces the gingiva's way goes to the gingiva (release_gum_on_normals).
// 5. Tidy (tidy_outlines): spurs and pinches left are removed. outline_report checks the result.
#pragma once

#include <span>
#include <vector>

#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/contact_refinement.hpp"
#include "orthoset/segmentation/region_growing.hpp"

namespace orthoset {

struct SmoothingOptions {
  int iterations = 2;  ///< majority sweeps
  int band_rings = 2;  ///< outline refinement: vertex rings on each side of an outline re-flooded (0 = off)
  /// A tooth the refinement would shrink below this share of its vertices keeps its outline.
  double min_kept = 0.7;
  /// Outline cut (smooth_outlines): vertex rings on each side of a tooth's outline within which the
  /// outline may move per pass (0 = off), and the passes.
  int cut_rings = 4;
  int cut_passes = 2;
  /// mm: in a full run (no `region`), a tooth whose cut on cut_rings rings reaches the band's outermost
  /// ring (its outline wants to move farther) is cut again on a band at least this wide, in rings of the
  /// outline's mean edge length (at most cut_max_rings), so that it spans the same groove width on a fine
  /// mesh as on the real scans' 0.7-1.2 mm edges, where cut_rings already covers 2.8 mm and more (0 =
  /// cut_rings only). seg7a: a 100k-vertex synthetic arch (0.27 mm edges) gets 8 rings instead of 4, which
  /// trims a molar's 1.3 mm flood of its gum (docs/segmentation.md, "Outline precision, round 7 (seg7a)").
  /// seg8a: only where the narrow cut reaches its edge, and not in incremental updates (a paint stroke,
  /// a moved seed: they cut on cut_rings), so a paint stroke on a 213k-face scan costs what it did without
  /// the band (22 ms CPU against 20-24 ms; always wide: 57 ms), with the same synthetic figures as always
  /// wide ("Outline precision, round 8 (seg8a)").
  double cut_band = 2.0;
  int cut_max_rings = 16;
  /// An outline edge costs its length x (cut_floor + exp(-cut_beta x c)), c = concavity (1/mm), capped
  /// at cut_max_concavity (the thinned boundary's wall counts as that), mixed from the edge's two
  /// vertices: cut_outer_share from the one outside the tooth where that is gingiva (0.5 = symmetric;
  /// 1 = the outline runs just inside the groove's deepest line; between two teeth always 0.5).
  double cut_beta = 4.0;  ///< mm
  /// The cost of an edge on the deepest groove, relative to a flat one. 0.01 (seg8a; seg7a measured it):
  /// exp(-4 c) is under 0.02 from c = 1 /mm on, so with 0.02 a groove of 1.2-2 /mm costs nearly the same
  /// everywhere. Against 0.02 on the 157 real scans: seeded 0.9258 -> 0.9259 (missed = 0: 0.9061 ->
  /// 0.9065, missed 47 -> 46), automatic 0.9205 -> 0.9208 (0.8780 -> 0.8795, id 0.8807 -> 0.8820, missed
  /// 102 -> 99); synthetic 100k automatic +0.0024 / +0.0037; with the ground-truth seeds 36 of the closed
  /// lower 20k arch takes 70 gum vertices more (0.9497 -> 0.9467; automatic 0.9532) (docs/segmentation.md,
  /// rounds 7 and 8).
  double cut_floor = 0.01;
  double cut_max_concavity = 2.0;  ///< 1/mm
  /// 0.55: on the synthetic arches, whose groove's deepest line is a vertex line labelled gingiva, seeded
  /// 0.940 -> 0.951 (20k); on the real-scan sample seeded 0.9282 -> 0.9295, automatic 0.9077 -> 0.9074;
  /// 0.6 / 0.7 / 1.0 lose 0.0003 / 0.006 / 0.012 seeded there (docs/segmentation.md, "Outline precision
  /// (seg6a)").
  double cut_outer_share = 0.55;
  /// 1/mm: a sharp groove. Where the median concavity of a tooth's outline vertices (before the cut; walls
  /// left out) exceeds this by e, every concavity of that tooth's cut is taken as min(c, cut_max_concavity
  /// + e) - e, and its outer share is cut_sharp_outer_share (0 = off). Without it, on a groove of 1.7-2
  /// /mm (a 100k-vertex synthetic arch) the deepest line and both rings beside it cost cut_floor alike
  /// (exp(-4 c) << 0.01), and the cut is a shortest loop among equals that gives the line to the crown.
  /// The real scans' grooves are 0.7-1 /mm: their teeth keep the plain cost. seg9a: automatic at 100k
  /// 0.9760 -> 0.980 (open upper, seed 1), 0.9709 -> 0.975 (closed lower, seed 2); 20k unchanged
  /// (docs/segmentation.md, "Outline precision, round 9 (seg9a)").
  double cut_sharp_groove = 1.0;
  double cut_sharp_outer_share = 0.8;
  /// 1/mm: a barrier value at or above this is a wall (the thinned boundary: GrowingOptions::wall, paint),
  /// not a measured concavity.
  double cut_wall_from = 100.0;
  /// A tooth the cut would shrink below this share of its vertices keeps its outline (in that pass).
  double cut_min_kept = 0.7;
  /// mm: a tooth's vertices within this (straight) distance of one of its seeds given as `keep` (see
  /// smooth_outlines) stay the tooth's in the cut (0 = off). The cut goes by concavity alone, and on an upper
  /// premolar or molar the central fissure is as concave as the gingival groove: without it the cut gave the
  /// lingual cusps the flood had to the gingiva. Seeded mode sets it
  /// (SegmentationOptions::centred_seed_keep_radius, with_centred_seeds), and ToothSegmenter gives the cut as
  /// `keep` the seeds with no free radius of their own (a user's clicks, not the automatic seeds a case
  /// recorded, which must give the automatic labels again).
  double cut_keep_radius = 0.0;
  /// mm: on a mesh whose median edge is shorter than this (0 = never), ToothSegmenter gives the cut a
  /// concavity of its own (cut_concavity), fitted over cut_curvature_radius (0 = the one-ring only),
  /// instead of the flood's 0.5 mm fit (FeatureOptions::curvature_radius), which there spans two rings
  /// and more and blurs the groove's deepest line over them. With it, the thinned boundary is no wall for
  /// the cut (its place across the groove is the 0.5 mm fit's; only paint, barrier >= cut_paint_from, still
  /// is). The labelled real scans (median edges 0.7-1.2 mm) and 20k-vertex synthetic arches (0.63 mm) kept
  /// the barrier at 0.4 mm (see below); a 100k-vertex arch (0.29 mm) takes its own: automatic 0.9796 / 0.9746
  /// -> 0.9823 / 0.9814 (open upper seed 1 / closed lower seed 2) (docs/segmentation.md, "Outline precision,
  /// round 10 (seg10a)"). On real scans made fine (16 labelled scans Loop-subdivided to 256k faces, median
  /// edge 0.17-0.26 mm like a full-resolution intra-oral scan) it cost automatic mode 0.9083 -> 0.9022
  /// (seg11), a neighbour taking a fifth of a crown on 4 lower arches: in automatic mode's first pass
  /// it gives the papilla tips between touching crowns to the crowns, which moves the first-pass gingiva
  /// away from the second pass's seeds and so widens their free disks (gum_clearance) across the contact.
  /// So the first pass cuts coarse (ToothSegmenter::set_seeds_with_coarse_cut): 0.9096 (seg12a; the
  /// synthetic figures unchanged). 0 = never.
  /// 0.75 (seg15a; 0.4 before): the fine cut pays wherever the edges are this short, not only under 0.4 mm.
  /// 20k-vertex synthetic arches (0.63-0.68 mm) automatic 0.9590 / 0.9535 -> 0.9640 / 0.9574 (open upper
  /// seed 1 / closed lower seed 2), 50k (0.49 mm) 0.9676 -> 0.9764; the 9 labelled real scans with median
  /// edges of 0.61-0.75 mm automatic +0.0077 on average (7 up, 2 down by <= 0.001), seeded +0.0036; the
  /// other 148 unchanged. Up to 0.85 mm (62 scans) the IoU still gains (+0.0005 over the corpus) but one
  /// scan's automatic numbering shifts (iosseg-015-lower id 0.93 -> 0.50); on every scan id 0.9450 -> 0.9395
  /// (docs/segmentation.md, "Coarse outlines, round 15 (seg15a)").
  double cut_fine_below = 0.75;
  double cut_curvature_radius = 0.0;  ///< mm
  double cut_paint_from = 1e6;  ///< 1/mm: a barrier at or above this is paint (GrowingOptions::painted_wall)
  /// In a full run (no `region`) where the cut has its own concavity (a fine mesh), refine_contacts follows
  /// it (seg7a's rule, d8ce084). 100k automatic, seeds 1-6: 0.9823 / 0.9814 / 0.9787 / 0.9771 / 0.9803 /
  /// 0.9780 -> 0.9825 / 0.9818 / 0.9803 / 0.9779 / 0.9804 / 0.9801 (seg10a). Not on coarse meshes: on the
  /// 157 real scans it cost automatic mode 3 missed teeth (115 -> 118) by moving the second pass's seeds
  /// (seg7a, round 7). smooth_outlines runs the contact rules in full runs only; since seg16e
  /// ToothSegmenter's incremental updates run them on the area they redo (tooth_segmenter.hpp).
  /// seg14a: then settle_contacts_on_planes (ContactOptions::plane_radius), in the same runs: 100k
  /// automatic, seeds 1-6 0.9825 / 0.9816 / 0.9805 / 0.9781 / 0.9804 / 0.9800 -> 0.9842 / 0.9842 / 0.9835 /
  /// 0.9817 / 0.9821 / 0.9837 (docs/segmentation.md, "Outline precision, round 14 (seg14a)"); on coarse
  /// meshes it cost the 157 real scans 0.0015-0.01. Since seg15a "fine" means a median edge under 0.75 mm
  /// (cut_fine_below), which 9 of the labelled scans have: both rules run there, with the fine cut.
  ContactOptions contacts = {};
  bool tidy = true;  ///< tidy_outlines after the cut (spurs and pinches removed)
};

/// Outline refinement: the vertices within `band_rings` rings of an outline between two labels are
/// flooded again from the band's edges (level 0, no tooth size terms), so that where the outline settles
/// depends on the groove under it only, not on the barriers a tooth's flood crossed on its way there.
/// `growing` gives the level step and the ridge rule. Seeds keep their label. With a `region`, only
/// outlines inside it are refined. Cost O(band log band + V).
void refine_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                     std::span<const Seed> seeds, std::vector<int>& labels, const GrowingOptions& growing,
                     const SmoothingOptions& options = {}, std::span<const int> region = {});

/// Smoothing along the groove: every tooth's outline is replaced by the cheapest closed cut within
/// `cut_rings` rings of it (a minimum s-t cut on the band: the tooth's vertices inside the band are the
/// source, the other labels' vertices outside it the sink; an edge costs its length x (cut_floor +
/// exp(-cut_beta x concavity)), so the outline runs along the groove's most concave line and is as short as
/// the groove allows: a discrete geodesic active contour). Vertices the tooth gives up go to the label
/// next to them. `barrier` = concavity (1/mm) per vertex (the thinned boundary's wall is the deepest line).
/// Seeds keep their label. With a `region`, only teeth holding a vertex of it are cut, within it. In a
/// full run a tooth whose cut reaches the band's outermost ring is cut again on `cut_band_rings` rings.
/// A non-empty `concavity` (1/mm per vertex, cut_concavity's) replaces the barrier's in the cost at every
/// vertex that is not paint (see SmoothingOptions::cut_fine_below). A tooth's vertices within
/// cut_keep_radius of one of its seeds in `keep` (seeds placed at the crown's centre) are not given up.
/// Cost O(band x flow augmentations) per tooth.
void smooth_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                     std::span<const Seed> seeds, std::vector<int>& labels,
                     const SmoothingOptions& options = {}, std::span<const int> region = {},
                     std::span<const double> concavity = {}, std::span<const Seed> keep = {});
/// The rings the cut's band spans on each side of an outline whose vertices are `outline`:
/// max(cut_rings, ceil(cut_band / their edges' mean length)), at most cut_max_rings. O(outline).
int cut_band_rings(const Mesh& mesh, std::span<const int> outline, const MeshTopology& topo,
                   const SmoothingOptions& options);
/// The cut's own concavity (1/mm per vertex: max(0, -k_min) of a fit over cut_curvature_radius) where
/// the mesh's median edge is under cut_fine_below; else empty (the cut then weighs the barrier). O(V).
std::vector<double> cut_concavity(const Mesh& mesh, const SmoothingOptions& options = {});
/// The median edge length of `mesh` (mm; one edge of each face sampled: about a third of the edges, evenly
/// spread), the measure of cut_fine_below and ContactOptions::plane_fine_below. 0 without faces. O(F).
double median_edge_length(const Mesh& mesh);
/// settle_contacts_on_planes once, or, on a mesh whose median edge (`median_edge`, mm: median_edge_length,
/// which callers that settle many times measure once) is under options.plane_fine_below,
/// with planes over plane_fine_radius, repeated until it changes nothing (at most plane_sweeps times; a
/// sweep after the first decides only the vertices changed by the one before and their neighbours); then
/// release_gum_on_normals, repeated the same way (at most gum_sweeps times).
/// smooth_outlines calls it in full runs on a fine mesh, ToothSegmenter's incremental updates on the area
/// they keep (`region`: the first sweep decides only its vertices; empty = all). Cost O(V + contact
/// vertices x the vertices within the radius) for the first sweep (O(region x ...) with a `region`),
/// O(changed x ...) for each later one.
void settle_contacts_until_stable(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                                  std::vector<int>& labels, const ContactOptions& options, double median_edge,
                                  std::span<const int> region = {});
/// One pass of smooth_outlines.
void cut_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                  std::span<const Seed> seeds, std::vector<int>& labels, const SmoothingOptions& options,
                  std::span<const int> region = {}, std::span<const double> concavity = {},
                  std::span<const Seed> keep = {});

/// Cleans `labels` in place (one label per vertex, -1 = unreached, which is treated as gingiva 0).
/// With a `region` (the vertices an incremental update changed, plus a margin), only the pieces touching
/// it are checked for a seed and only its vertices are swept, so the cost follows the change, not the mesh
/// (islands are found from their region vertices, so a change must lie inside the region). With the
/// `mesh`, the search from a region vertex for its tooth's seed goes toward the seed first (the same
/// result, found sooner).
void clean_labels(const MeshTopology& topo, std::span<const Seed> seeds, std::vector<int>& labels,
                  const SmoothingOptions& options = {}, std::span<const int> region = {},
                  const Mesh* mesh = nullptr);

/// Makes every tooth outline a clean loop where it is not: a tooth vertex in none of the tooth's faces
/// (a spur) or where the tooth's faces meet in more than one fan (a pinch) goes to the label most of its
/// other neighbours carry, until none is left (then islands are re-assigned as in clean_labels). Seeds
/// keep their label. With a `region`, only its vertices are checked. Returns the vertices changed.
int tidy_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                  std::vector<int>& labels, std::span<const int> region = {});

/// The shape of one label's outline. The label's area is the set of faces whose three vertices carry it;
/// its outline = the edges with exactly one such face (scan-border edges of the area included: a tooth
/// cut by the scan's border has them in its loop).
struct OutlineReport {
  int pieces = 0;      ///< connected pieces of the label's vertices (edge-connected)
  int loops = 0;       ///< connected pieces of the outline edges (not counting the scan_holes)
  int scan_holes = 0;  ///< pieces of the outline made of scan-border edges only (holes in the scan)
  int pinches = 0;     ///< outline vertices with more than two outline edges (figure-eight, touching loops)
  int spurs = 0;       ///< vertices of the label in none of its faces (one-vertex spikes, one-ring strings)
  int length = 0;      ///< outline edges
  /// One clean closed loop: one piece, one loop, no pinch, no spur.
  bool clean() const noexcept { return pieces == 1 && loops == 1 && pinches == 0 && spurs == 0; }
};

/// Outline of `label` in `labels` (one per vertex). O(V + F).
OutlineReport outline_report(const Mesh& mesh, const MeshTopology& topo, std::span<const int> labels,
                             int label);

}  // namespace orthoset
