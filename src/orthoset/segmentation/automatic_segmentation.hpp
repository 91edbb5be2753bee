// Automatic mode: seeds, segmentation and FDI numbers with no click (auto_seeding.hpp, arch_partition.hpp;
// fdi_numbering.hpp renumbers teeth after corrections).
#pragma once

#include "orthoset/io/labels.hpp"
#include "orthoset/segmentation/auto_seeding.hpp"
#include "orthoset/segmentation/fdi_numbering.hpp"
#include "orthoset/segmentation/tooth_segmenter.hpp"

namespace orthoset {

struct AutomaticOptions {
  AutoSeedOptions seeding = {};
  NumberingOptions numbering = {};
  Jaw jaw = Jaw::kUnknown;  ///< kUnknown: detected from the scan (auto_seeding.hpp)
  /// Two passes: the first floods from the crown pieces' seeds (auto_seeding.hpp: one per piece, often off
  /// the crown's centre, with the short free radius of SegmentationOptions::growing); the second regrows
  /// every tooth from one seed near its crown's centre, as in seeded mode (ToothSegmenter::
  /// set_centred_seeds): the vertex of its first-pass region nearest to the centroid of its seeded pieces
  /// (ToothCandidate::crown_centroid), among those whose distance inside the region to its outline is at
  /// least centre_depth_share of the region's largest. Its free radius is at most its distance along the
  /// surface to the first pass's gingiva - gum_clearance (< 0: not limited), so the free disk stays on the
  /// crown. Off: the first pass is the result.
  bool reseed_at_centres = true;
  double centre_depth_share = 0.3;
  double gum_clearance = 0.5;  ///< mm
  /// An incisor's or canine's second-pass free radius is also at most front_free_share of its type's mean
  /// crown width (fdi_numbering.hpp; <= 0: no such limit). A front crown has no fissure for its seed to
  /// cross, and the distance to the first pass's gingiva overstates the room where the first pass
  /// flooded it (its own region or its neighbour's: ToothSegmenter's cap, half the width + 1 mm, then
  /// reaches over the crown's edge). Premolars and molars keep the longer radius: their seeds must
  /// cross the central fissure (at 0.5 for every tooth two molars were grown as two regions each,
  /// iosseg-091-lower and iosseg-072-lower). Whole corpus: docs/segmentation.md, "Automatic numbering,
  /// round 15".
  double front_free_share = 0.55;
  /// The second pass also seeds each crown piece that the partition left out and the first pass gave to
  /// the gingiva, when its top lies within unclaimed_top_depth of the crown level, it has
  /// unclaimed_min_area, lies within crown_curve_offset of the arch curve, at least unclaimed_clearance
  /// along the arch from the teeth on either side, and exactly one number is free between them, or the two
  /// central incisors' (behind the last teeth such pieces are mostly gingiva: never there). It gets that
  /// number (of the two centrals, the one on its side of the midline).
  /// A tooth whose second-pass region holds more than this share of first-pass gingiva grows from its
  /// first-pass seeds (with the first pass's free radius) in a third flood (<= 0: never).
  double leak_share = 0.15;
  /// Then each first-pass seed of a tooth (one per crown part: auto_seeding.hpp) that this pass gave to the
  /// gingiva, or whose piece it gave there for at least regain_piece_share of its area (the seed itself
  /// still in the tooth), is added back to its tooth, with the first pass's free radius, and the arch
  /// grown once more,
  /// when its piece is a crown's part: its top within seeding.crown_top_depth of the crown level, convex
  /// like cusps (area-weighted mean k_max at least regain_min_kmax), and the tooth's region with it spans
  /// at most regain_max_share of its type's mean width along the arch (5-95 % area quantiles; wider, it
  /// holds a second crown, as in split_wide_incisors). A centred seed's flood can stop at a fissure and
  /// leave a molar's other cusps to the gingiva, which the first pass, seeded on every cusp, had given to
  /// the tooth. On the corpus (the seeds lost to the gingiva in the final labels without this rule) 47 of
  /// the 50 on a GT crown have k_max >= 0.45, 9 of the 43 on the gingiva (pieces the partition had grouped
  /// with a tooth, which the second pass rightly gave up); of the seeds still in their tooth whose piece
  /// lies >= 30 % on the gingiva, 22 are on a GT crown and 5 on the gingiva. Whole corpus 94 -> 82 missed
  /// teeth, 73 -> 62 extra. The top limit keeps the synthetic arches' cervical bulges out (pieces 3.35-3.6 mm
  /// under the crown level with k_max 0.9-1.0: regained, 47 of the closed lower arch at 100k flooded 2254
  /// gingiva vertices).
  bool regain_seeded_parts = true;
  double regain_min_kmax = 0.45;  ///< 1/mm
  double regain_max_share = 1.45;
  double regain_piece_share = 0.3;
  bool add_unclaimed_pieces = true;
  double unclaimed_top_depth = 1.0;  ///< mm
  double unclaimed_min_area = 8.0;   ///< mm²
  double unclaimed_clearance = 4.0;  ///< mm
  /// mm: when the free numbers are the two central incisors, a piece farther than this from the midline
  /// takes the one on its side of it.
  double unclaimed_midline_clearance = 1.0;
  /// The second pass also seeds the molar that the partition left out behind the last tooth of a side:
  /// the crown pieces there that the first pass gave to the gingiva, within end_molar_reach along the arch
  /// of that tooth, whose top lies within end_molar_top_depth of the crown level and at most
  /// end_molar_rise above the last tooth's top (a retromolar pad or the ramus rises higher), with
  /// unclaimed_min_area, within crown_curve_offset of the arch curve and convex like cusps (mean k_max
  /// above end_molar_min_kmax, mean k_min above 0; the gingiva there is flat or concave). They form one
  /// tooth with the next number (up to 8).
  bool add_end_molars = true;
  double end_molar_reach = 8.0;      ///< mm
  double end_molar_top_depth = 2.5;  ///< mm
  double end_molar_rise = 0.2;       ///< mm
  double end_molar_min_kmax = 0.45;  ///< 1/mm
  /// After the second pass, a lower incisor or canine whose region is wider along the arch than
  /// wide_incisor_share of its type's mean width (5.4, 5.9, 6.9 mm) holds two crowns joined by a weak
  /// interproximal groove: it is cut at its area's median arch position and both halves are seeded, with
  /// its number and the free number next to it (the other central incisor when the cut lies within
  /// wide_incisor_midline of the midline, else the free neighbour on its side), and grown again. No upper
  /// tooth is cut: a wide upper region is far more often one crown that flooded its gingiva (on samples A
  /// and B every lower one above 1.45 held two crowns, 8 of 14 upper ones one).
  bool split_wide_incisors = true;
  double wide_incisor_share = 1.45;
  double wide_incisor_midline = 2.5;  ///< mm
  /// After the second pass, two neighbouring teeth along the arch whose regions' centroids lie closer than
  /// split_crown_share of the mean of their types' crown widths (fdi_numbering.hpp) are one crown grown
  /// from two seeds (its pieces were partitioned into two narrow teeth): they become one tooth with the
  /// number nearer the midline, and that side is numbered again from the spacing of its teeth (the split
  /// had used one number too many; the side may or may not have skipped one behind it to make up for
  /// it): positions 1..8 by dynamic programming on the distances, in the occlusal plane, from the
  /// midline's point on the crown curve to the first tooth and from each tooth to the next, against the
  /// jaw's mean crown widths (scale 0.85-1.15), renumber_skip_cost per position left free. When one part
  /// has less than split_crown_speck of the other's area (a speck), or the two lie across the midline,
  /// the larger part's number is kept and nothing is renumbered. On the corpus every pair of teeth
  /// closer than 0.6 lay on one crown (12) or was a crown and the gingiva behind it (2); the nearest
  /// pair of two crowns 0.63.
  bool merge_split_crowns = true;
  double split_crown_share = 0.6;
  /// Also merged: two teeth of one side closer than split_half_share whose larger region has less than
  /// split_half_area of the larger of the other side's teeth with the same two numbers (each is half a
  /// crown the other side has whole; 0: never). On the corpus (round 14) it merges iosseg-040-upper's 16
  /// and 17 and t3ds-013TXGFK-upper's 11 and 12, each pair on one crown; of the pairs of two crowns closer
  /// than 0.75, the nearest to it has 0.60 of the other side's (iosseg-038-lower 36 and 37).
  double split_half_share = 0.75;
  double split_half_area = 0.55;
  double split_crown_speck = 0.25;
  double renumber_skip_cost = 2.0;  ///< mm-equivalent: per position left free when a side is renumbered
  /// At the end, a third molar (position 8) whose region is flat goes to the gingiva: area-weighted mean
  /// k_max below flat_molar_max_kmax or mean k_min above flat_molar_max_kmin. A crown is convex across
  /// its cusps and its outline runs along a concave groove; the retromolar pad, the tuberosity and the
  /// gingiva behind the last molar are flatter (on the corpus 28 of the 36 predicted 8s on the gingiva,
  /// and 1 of the 29 on a crown, have such a region). Other positions are never dropped: a real second
  /// molar is often as flat (18 of 210 would go). A third molar nearly as large as its second molar
  /// keeps its number whatever its k_min (flat_molar_crown_share, below).
  bool drop_flat_third_molars = true;
  /// mm²: at the end, a tooth whose region is smaller than this goes to its surroundings (a seed whose
  /// flood was cut off at once; crowns have 30 mm² and more; on the corpus 5 regions of one vertex).
  double min_tooth_area = 5.0;
  /// 1/mm: at the end, a tooth of any position whose region's area-weighted mean k_max is below this goes
  /// to the gingiva (on the corpus 8 regions on the gingiva, none of the 2119 on a crown: their lowest
  /// is 0.288).
  double flat_tooth_max_kmax = 0.275;
  /// Then a tooth between two others along the arch (not a third molar) whose region has less than
  /// gum_fragment_share of the smaller neighbour's area and is concave (area-weighted mean k_min below
  /// gum_fragment_max_kmin) is a strip of the gingival margin, not a crown: a crown is convex across its
  /// surface or flat, while the groove along a crown's cervical edge is concave. It goes to the gingiva
  /// and its side is numbered again from its spacing (number_side_by_spacing, its first tooth's position
  /// kept), so the teeth behind it are not shifted by one. On the corpus (round 15) four interior regions
  /// have less than 0.45 of their smaller neighbour: the one on the gingiva has mean k_min -0.40
  /// (iosseg-072-upper's 22, 87 % gingiva), the three on crowns -0.05 to -0.18; the most concave regions
  /// on a crown (down to -0.49: an end molar, a premolar of t3ds-JDRJHMFZ-lower) are under 0.45 of no
  /// neighbour.
  bool drop_gum_fragments = true;
  double gum_fragment_share = 0.45;
  double gum_fragment_max_kmin = -0.3;  ///< 1/mm
  /// At the end, the regions' areas check the numbers at the midline. In an upper jaw (central incisor
  /// 8.6 mm wide, lateral 6.6: the centrals' crowns are the largest in front), two neighbouring teeth
  /// across the midline are the centrals when the smaller of them has at least central_shift_ratio of the
  /// larger of their two outer neighbours' areas and more than the pair across the chosen midline has:
  /// then both sides are numbered again (fdi_numbering.hpp, number_side_by_spacing) from position 1. With
  /// the midline kept, a side whose tooth next to it is numbered 2 or more while the other side's is a 1 is
  /// numbered again from 1 when that tooth has central_ratio to 1 / central_ratio of the other central's
  /// area (more: it holds two crowns), from 2 when it has less than lateral_ratio and is numbered 3 or
  /// more (unless the other central is larger than central_oversize times the mean of the 3s and 4s: a
  /// region over two crowns). In a lower jaw (centrals 5.4 mm, laterals 5.9: the areas tell nothing) only
  /// that last check, and the side is numbered from 1 whatever the size: no lower scan of the corpus
  /// misses one central and keeps the other, and the one lower side the partition numbered from 2
  /// (iosseg-033-lower) was a tooth off.
  bool number_centrals_by_area = true;
  double central_shift_ratio = 1.15;
  double central_ratio = 0.85;
  double lateral_ratio = 0.75;
  double central_oversize = 1.5;
  /// Before that, in either jaw, the first molars check the midline: a first molar's crown is 1.5-1.8
  /// times a premolar's, so a side whose first five teeth are numbered 1..5 with the fifth a molar by its
  /// area (at least first_molar_share of the largest of the four before it, the fourth not) lacks a tooth
  /// in front of its molar, and when the other side starts at 1, has six teeth or more and no molar among
  /// its fourth and fifth (neither reaches premolar_share of the largest before it), that side has one
  /// too many: the midline lies one tooth over. The tooth next to it on the long side goes to the short
  /// side, and both sides are numbered again from 1 by their spacing (as above). On the corpus (the rule
  /// on and off, round 13's seeding without its convexity test) it fires on
  /// the three lower scans numbered a tooth off across the midline (iosseg-036-lower, iosseg-091-lower,
  /// t3ds-JDRJHMFZ-lower: fifth teeth 1.63, 1.55, 1.95 of the largest before them, the long sides' fourth
  /// and fifth at most 1.13) and on no other (the nearest: iosseg-069-lower's 45 at 1.42; mixed
  /// dentitions whose second deciduous molars look like molars, iosseg-072-lower and t3ds-ZGH1UT1Q-lower,
  /// have one on the long side too: 1.31, 1.39).
  bool midline_by_first_molars = true;
  double first_molar_share = 1.5;
  double premolar_share = 1.25;
  /// Then, when on both sides the tooth numbered 5 is a molar by its area (at least extraction_molar_share
  /// of the larger of the 3's and the 4's: a first molar's crown is about 1.5-1.8 times a premolar's or a
  /// canine's), the arch is an extraction case numbered as a full one (both first premolars missing,
  /// their spaces closed): every tooth from the 4 on is numbered one on (none may be an 8 already). On the
  /// corpus: iosseg-017-upper (1.67 on its weaker side); the highest of the others 1.40 (iosseg-009-upper).
  bool renumber_extractions = true;
  double extraction_molar_share = 1.5;
  /// Then, when each side has one premolar between its 3 and its 6 and the two are numbered differently
  /// (a 4 on one side, a 5 on the other), the 4 is numbered 5: premolars are mostly extracted in pairs,
  /// both sides alike, and the first premolars are the ones taken (the partition cannot tell two premolars
  /// apart by their widths: arch_partition.hpp's closed spaces). On the corpus 11 of the 14 sides with one
  /// premolar between a canine and a first molar lack their first premolar; of the 5 arches with one
  /// premolar missing on each side, 4 lack both first premolars (iosseg-017-lower/-upper, iosseg-078-lower,
  /// iosseg-083-upper), alsh-014C-upper lacks 15 and 24 (this rule would number its 14 as 15).
  bool match_extraction_sides = true;
  /// When the jaw is detected (jaw kUnknown): the grown teeth's central pair share (the smaller area of
  /// the two teeth next to the midline over the larger of their outer neighbours': upper centrals are the
  /// largest front crowns, lower ones the smallest; on the corpus median 1.35 in upper jaws, 0.75 in
  /// lower ones) is weighed with the jaw score: jaw_score + jaw_centrals_weight * (share -
  /// jaw_centrals_share). When its sign overturns the jaw, the arch is segmented again for the other jaw
  /// (on the corpus: the two scans in the wrong jaw, none of the others). 0: never.
  double jaw_centrals_weight = 5.0;
  double jaw_centrals_share = 1.05;
  /// Once the jaw is decided (the jaw check above reads the central incisors' areas), in a lower jaw: an
  /// incisor or canine (1..3) whose region has at least double_crown_share of the larger of its two
  /// neighbours' areas along the arch holds two crowns (lower front crowns are alike in size). In an upper
  /// jaw (crowns of unlike sizes: centrals 8.6 mm, laterals 6.6; a crown that flooded its gingiva grows in
  /// area, not along the arch) the same for positions 1..5 when the region also spans at least
  /// double_crown_width_share of its type's mean width along the arch (5-95 % area quantiles; <= 0: never
  /// in an upper jaw). The region (the largest share, one per arch) is cut at its area's median arch
  /// position, each half seeded at its most central vertex, and the arch grown once more with the sides
  /// that hold a half numbered again by their spacing (fit_side_by_spacing, renumber_skip_cost). A side's
  /// tooth next to the midline keeps its position (a side the partition numbered from a lateral stays
  /// so); a half there takes the region's position or the one before it (the partition numbered the region
  /// from its centre, between the two crowns); for a central incisor whose other side starts with a central
  /// too the midline may also lie between the halves. Of these, the numbering whose two sides (the kept
  /// ones too) fit the spacing best is taken. Unlike split_wide_incisors no free number is needed: the
  /// numbers behind the cut move on. On the corpus (round 14) the two lower regions over two crowns have
  /// 1.82-1.83 of their larger neighbour, the highest over one crown 1.56 (a canine; incisors 1.41); the
  /// five upper regions of 1..5 over 1.7 and 1.6 hold two crowns each (iosseg-069-upper 23, -071-upper 14,
  /// -093-upper 12, -040-upper 21, alsh-024C-upper 15: widths 1.69-2.89), the two over 1.7 in area on one
  /// crown are 1.15 and 1.50 wide (t3ds-01EDMPPZ-upper 13, t3ds-013TXGFK-upper 21).
  /// Last (after split_double_front_crowns): a side that skips a position between two of its teeth which
  /// the other side has, while its spacing (fit_side_by_spacing, its first tooth's position kept) skips none
  /// and fits better by at least unspaced_gap_cost (mm-equivalent), is numbered by its spacing: where the
  /// arch has no room for a tooth, the partition's skip (chosen by the crowns' widths) is wrong, unless a
  /// space was closed. Extraction cases skip the same position on both sides and are left alone. On the
  /// corpus (round 15) the sides it renumbers gain 11 GT teeth numbered right and lose 3 (a front tooth
  /// missing with its space closed, iosseg-022-lower and alsh-014C-upper); below 5 the nearest side it
  /// would get wrong fits 4.6 better (alsh-013C-upper), above it the nearest it gets right 5.8.
  bool close_unspaced_gaps = true;
  double unspaced_gap_cost = 5.0;
  /// After split_double_front_crowns, the last tooth of a side (the farthest from the midline) goes to the
  /// gingiva when its region has less than gum_end_share of the area of the tooth before it and its
  /// outline does not run along a concave groove: the area-weighted mean k_min of its outline vertices
  /// (those with a neighbour of another label; the scan's border is left out, its curvature is
  /// unreliable) is above gum_end_min_outline_kmin. A crown's outline follows the gingival and the
  /// interproximal grooves; a region grown on the retromolar pad, the tuberosity or the gingiva behind
  /// the last molar has no such rim. On the corpus (round 16: the last teeth with less than 0.5 of the
  /// tooth before them) the regions on the gingiva have outline means of -0.12, -0.22, -0.26, -0.28 (it
  /// drops these four: iosseg-072-upper, t3ds-KBN31K7D-upper, t3ds-Q5GSR6N2-lower, iosseg-075-lower),
  /// -0.42, -0.48, -0.61 and -0.70; the regions on a crown -0.40 (iosseg-092-upper's 28, a third of its
  /// crown), -0.45 (iosseg-008-upper's 18, matched) and below. A region is the last one of its side and
  /// nothing behind it is renumbered.
  bool drop_gum_ends = true;
  double gum_end_share = 0.5;
  double gum_end_min_outline_kmin = -0.35;  ///< 1/mm
  /// Then two teeth of one side whose centroids lie closer along the crown curve than split_arch_share of
  /// the mean of their types' crown widths are one crown grown from two seeds side by side (a buccal and a
  /// lingual part; a half of split_double_front_crowns on its neighbour's crown): they are merged as in
  /// merge_split_crowns (the number nearer the midline kept, the side numbered again by its spacing; 0:
  /// never). merge_split_crowns measures the 3-D distance of the centroids, which the parts' buccal and
  /// lingual offsets keep above its 0.6. On the corpus (round 16, the final teeth) the pairs closer than
  /// 0.4 along the arch lie on one crown each (alsh-024C-upper 16/17 0.05, iosseg-081-upper 17/18 0.27,
  /// t3ds-4O6ZE6F3-upper 27/28 0.36), the nearest pair of two crowns at 0.43 (t3ds-JDRJHMFZ-lower 45/46):
  /// 0.4 lies between (a thin margin).
  /// In merge_split_crowns' place (before the jaw check and the front cuts) it also merged a pair of
  /// iosseg-072-upper there and shifted that side's numbers, so it runs at the end only.
  double split_arch_share = 0.4;
  /// Last of all, the final flood: every tooth is grown again from its seeds and one more at its
  /// region's central vertex (central_vertices, seeds_from_labels.hpp: where a user would click), its
  /// number kept. That seed's free radius is a seed's at a crown's centre
  /// (SegmentationOptions::centred_seed_free_radius, at most half its type's width + free_radius_margin),
  /// within the region's distance to the gingiva less gum_clearance and front_free_share as in the second
  /// pass, and is the seed's own (a case replays it). The automatic seeds lie on the crown pieces (a
  /// molar's cusps, the part of a crown the first pass grew); after the rules a region's centre adds a
  /// seed whose free disk spans the crown. The result is kept unless a tooth is lost or some tooth's
  /// region falls under final_flood_min_share of its area before it (then the seeds before it are set
  /// again): a tooth whose region grows can take a neighbour's crown. On the corpus (docs/segmentation.md,
  /// "Automatic numbering, round 17 (seg17b)"): mean tooth IoU 0.9265 -> 0.9277, FDI id 0.9537 ->
  /// 0.9542, TSA 0.9172 -> 0.9181, missed / extra 63 / 41 -> 62 / 40; on main after round 17's other
  /// merges 0.9285 -> 0.9297, id 0.9537 -> 0.9542, TSA 0.9183 -> 0.9191. From the central seed alone (the
  /// seeds before it dropped) 0.9285 with id 0.9537, but a premolar seeded in its fissure lost a cusp
  /// (the 20k synthetic open upper arch's 25, IoU 0.954 -> 0.913) and the 20k closed upper arch fell by
  /// 0.0013. It floods the whole arch once more: the 213k-face benchmark 1.68-1.80 s before round 17, 2.09 s
  /// with it (idle, alternated; goal 3 s), the 16k one about +15 % (goal 0.5 s).
  bool final_central_flood = true;
  double final_flood_min_share = 0.9;
  /// Before that check, a tooth whose regrown region runs off its grooves keeps the seeds it had before
  /// the final flood (the arch floods once more): its gum outline lies under final_flood_groove_share on
  /// or next to the feature region, and less so than its region's before (teeth_off_their_grooves,
  /// final_flood.hpp). A region bounded by the gingival groove has nearly all its gum outline there; one
  /// that flooded the gum past a weak groove ends off it (iosseg-070-upper's 17 took 16's crown half and
  /// the gum beside it, groove share 0.87 -> 0.53, IoU 0.92 -> 0.49). 0: off. On the corpus
  /// (docs/segmentation.md, "Final flood and worst scans, round 18 (seg18d)"): mean tooth IoU 0.9297 ->
  /// 0.9299, FDI id 0.9542 -> 0.9546, missed / extra 62 / 40 -> 61 / 39.
  double final_flood_groove_share = 0.8;
  /// Last of all, the teeth as a user would click them: one seed per numbered tooth at its region's
  /// central vertex (central_vertices, seeds_from_labels.hpp), its number kept, and the arch segmented once
  /// more with seeded mode's options (ToothSegmenter::set_clicked_seeds: free radius, the cut's keep
  /// radius, crown shapes, cells and centres), so that an automatic run ends as a user's seeded run from
  /// its own teeth would. Each seed's free disk is capped (ToothSeed::free_cap) by its region's distance to
  /// the gingiva less gum_clearance: the demo's lower first molars, seeded at their centres with the full
  /// 6.5 mm disk, crossed the buccal groove and took 516 / 639 gum vertices (demo lower 0.9833 -> 0.9638;
  /// capped 0.9845). On the corpus (docs/segmentation.md, "Clicked seeds, round 18 (lead)"): mean tooth
  /// IoU 0.9305 -> 0.9354, FDI id 0.9556 -> 0.9576, TSA 0.9207 -> 0.9239, missed / extra 55 / 39 ->
  /// 50 / 34; both halves gain. The corrections that follow run with seeded mode's options too.
  bool reseed_as_clicked = true;
  /// The last tooth of each quadrant, when it is a molar (position 6-8), gets its clicked seed's free
  /// disk without the gingiva cap (free_cap): an end molar's region before the pass is often half its
  /// crown (the rest gingiva), so the cap, that region's distance to the gingiva, kept the regrown region
  /// half too (iosseg-076-upper 18, iosseg-042-lower 48, iosseg-092-upper 28, alsh-026C-upper 17: matched
  /// now). The first molars that crossed the buccal groove with the full disk (the demo's lower 36 / 46)
  /// are not end molars. On the corpus (docs/segmentation.md, "Numbers and the clicked pass, round 19
  /// (seg19d)"; with clicked_keep_share): mean tooth IoU 0.9357 -> 0.9354, FDI id 0.9585 -> 0.9607, TSA
  /// 0.9245 -> 0.9249, missed / extra 47 / 31 -> 42 / 26; the synthetic arches unchanged.
  bool clicked_end_molars_uncapped = true;
  /// After the clicked pass, a tooth whose clicked region keeps under this share of the region it had
  /// before the pass (teeth_shrunk_by_a_flood, final_flood.hpp) is given other seeds and the arch is
  /// segmented once more: one that lost most of it to the gingiva gets its seeds from before the pass back
  /// (a clicked seed at a half-grown end molar's region centre, its disk capped by that region, regrows
  /// less of the crown: iosseg-019-lower's 48 219 -> 127 vertices, missed); one that lost it to its
  /// neighbours keeps its clicked seed as an automatic one, without its type's crown shape (the shapes of
  /// wrong numbers: alsh-013C-upper's 13, numbered 12, went to 14 numbered 13; 0.89 -> 0.78 on all teeth).
  /// 0: off. Only scans where a tooth shrinks flood once more (6 of 157; neither benchmark scan). On the
  /// corpus (docs/segmentation.md, "Numbers and the clicked pass, round 19 (seg19d)"): mean tooth IoU
  /// 0.9354 -> 0.9357, FDI id 0.9576 -> 0.9585, TSA 0.9239 -> 0.9245, missed / extra 50 / 34 -> 47 / 31.
  double clicked_keep_share = 0.6;
  bool split_double_front_crowns = true;
  double double_crown_share = 1.7;
  double double_crown_width_share = 1.6;
  double flat_molar_max_kmax = 0.30;    ///< 1/mm
  double flat_molar_max_kmin = -0.115;  ///< 1/mm
  /// The k_min test spares a third molar whose region has at least flat_molar_crown_share of the area of
  /// the second molar of its side (0: never): a crown as large as the molar before it (an erupted third
  /// molar is 0.9-1.0 of the second's width), while the gingiva behind the last molar that a seed floods
  /// is a fraction of it. Third molars with weak fissures and wide smooth sides have mean k_min -0.10 to
  /// -0.12 (the synthetic 16-tooth lower arches: 0.92-1.0 of their 7's area, mean k_max 0.40-0.44, dropped
  /// before, with the 7 then grown over both crowns); the k_max test still applies to every third molar.
  double flat_molar_crown_share = 0.8;
};

struct AutomaticResult {
  ArchFrame frame;
  Jaw jaw = Jaw::kUnknown;  ///< given or detected
  int teeth = 0;            ///< teeth found
};

/// Seeds `segmenter` automatically, segments and numbers the teeth (the segmenter then holds numbered seeds
/// and can be corrected as usual). With reseed_at_centres it floods two or three times (first pass, second
/// pass, and the leak guard's third flood when a tooth leaked; then the rules' floods where they fire, and
/// the final flood, final_central_flood), then holds the last pass's seeds, which reproduce the result in
/// seeded mode (free radii included).
AutomaticResult segment_automatically(ToothSegmenter& segmenter, const AutomaticOptions& options = {});

/// Numbers the segmenter's current teeth from their grown regions (after corrections, too).
Jaw renumber_teeth(ToothSegmenter& segmenter, const ArchFrame& frame, Jaw jaw,
                   const NumberingOptions& options = {});

}  // namespace orthoset
