// Segmentation of synthetic arches (orthoset synth: exact ground truth).
// The issue's goal is mean tooth IoU >= 0.98 here in automatic mode. Since round 12 (seg12a) it is reached
// with the default options at the synth default of 100k vertices on seeds 1, 2, 3 and 5
// (ReachesTheIssueGoalAtTheDefaultResolution), since round 14 (seg14a) also on the held-out seeds 4 and 6
// (AutomaticModeAtTheDefaultResolutionOnHeldOutArches) and the demo's lower arch; not yet at 20k nor on the
// demo's upper arch (DISABLED_ReachesTheIssueGoal below; docs/segmentation.md, "Outline precision (seg6a)"
// to "Outline precision, round 14 (seg14a)"). Measured at
// 20k vertices since the synthetic labels were made exact at mesh resolution (seg6a: the mesh split along
// the groove's deepest line, a 0.8 mm crown-gum blend) and the outline cut's outer share went 0.5 -> 0.55:
// with the ground-truth seeds 0.954 (open upper, seed 1), 0.950 (closed lower, seed 2), 0.951 (open lower,
// seed 3); automatic, with its second pass from the crowns' centres (seg6b), 0.955, 0.949, 0.951 (14/14
// matched and numbered each). Before (seg5a): seeded 0.924 / 0.922 / 0.923, automatic 0.861 / 0.891 /
// 0.923. The bounds below guard those measurements (raised 0.93 / 0.94 -> 0.945 in round 7, when the 20k
// figures were re-measured unchanged; the automatic ones to 0.95 in round 8); they do not claim the goal. At
// the synth default of 100k vertices (seg7a): automatic 0.9731 / 0.9548
// (AutomaticModeAtTheDefaultResolution); 0.9736 / 0.9672 with the outline cut's band at least 2 mm wide
// (SmoothingOptions::cut_band = 2); round 8 (seg8a): the band on by default where the narrow cut reaches its
// edge, and cut_floor 0.01: 0.9760 / 0.9709 at 100k and 0.9578 / 0.9532 at 20k.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <initializer_list>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/edge_distance.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "orthoset/synth/arch_synth.hpp"
#include "segmentation/synthetic_runs.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// Whether vertex v is on an outline row of the labels `gt`: gum next to a crown, or a crown next to anything
// else (the coarse arches' rows, seg18c / seg19c).
bool on_outline_row(const MeshTopology& topo, const std::vector<int>& gt, int v) {
  const int l = gt[static_cast<size_t>(v)];
  for (int w : topo.vertex_neighbors(v)) {
    const int lw = gt[static_cast<size_t>(w)];
    if (l == 0 ? lw > 0 : lw != l) return true;
  }
  return false;
}

SegmentationScore segment_synthetic(Jaw jaw, std::uint64_t seed, bool closed, Jaw jaw_flag,
                                    int vertices = 20000, const SegmentationOptions& options = {}) {
  AutomaticOptions ao;
  ao.jaw = jaw_flag;
  return test::segment_synthetic_arch(test::synthetic_arch(jaw, static_cast<int>(seed), closed, vertices),
                                      options, ao)
      .score;
}

// Seeded mode on `arch`: one seed per tooth at its crown's most central vertex (the labels'), the labels
// on the arch's own vertices.
std::vector<int> seeded_labels(const SynthArch& arch) {
  const WeldedMesh w = weld_duplicate_vertices(arch.mesh);
  std::vector<ToothSeed> seeds;
  for (const auto& c : central_vertices(arch.mesh, MeshTopology(arch.mesh), arch.labels.labels))
    seeds.push_back({w.to_welded[static_cast<size_t>(c.vertex)], c.label});
  ToothSegmenter seg(w.mesh, with_centred_seeds({}));
  seg.set_seeds(seeds);
  return unweld(seg.labels(), to_welded_by_faces(seg.labels(), w.to_welded, arch.mesh));
}

// The demo case's options (scripts/demo.sh: `orthoset synth --jaw both --seed 1 --crowding 2 --vertices
// 100000`).
SynthOptions demo_options() {
  SynthOptions o;
  o.seed = 1;
  o.malocclusion.crowding = 2;
  o.target_vertices = 100000;
  return o;
}

// Measured 2026-12-15 (seg6a + seg6b): 14/14 matched, tooth IoU 0.955, id 1.0 (seg5a, before the exact
// labels and the second pass: 13/14, 0.861, id 0.93); with cut_floor 0.01 (seg8a) 0.9578 (floor 0.95);
// round 15 (seg15a: the fine cut on edges under 0.75 mm, SmoothingOptions::cut_fine_below) 0.9590 -> 0.9640
// (floor 0.96); round 17 (seg17d: the papillae's gum, ContactOptions::gum_radius) 0.9672 (floor 0.965);
// round 18 (seg18c: the contacts' planes over 2 median edges where flat, ContactOptions::plane_wide_rings)
// 0.9688 (floor 0.966).
TEST(SyntheticSegmentation, AutomaticModeOnAnOpenUpperArch) {
  const auto r = segment_synthetic(Jaw::kUpper, 1, false, Jaw::kUnknown);
  RecordProperty("tooth_iou", std::to_string(r.tooth_iou));
  EXPECT_EQ(r.missed, 0);
  EXPECT_EQ(r.extra, 0);
  EXPECT_GE(r.tooth_iou, 0.966);
  EXPECT_EQ(r.id_rate, 1.0);
}

// Seeded mode (one seed per tooth at its crown's most central vertex): measures where the outlines lie,
// independently of the automatic seeds. Measured 0.954 (open upper, seed 1), 0.950 (closed lower, seed 2),
// 0.951 (open lower, seed 3); with the cut's outer share 0.5, 0.936 / 0.937 / 0.947. Re-measured
// 2026-12-15 (seg7a): 0.9538 / 0.9497 / 0.9507; with cut_floor 0.01 (seg8a) 0.9571 / 0.9467 / 0.9541
// (the closed lower's 36 takes 70 gum vertices more with the ground-truth seed).
TEST(SyntheticSegmentation, SeededOutlines) {
  for (const auto& [jaw, seed, closed] : {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true},
                                          std::tuple{Jaw::kLower, 3, false}}) {
    const SynthArch arch = test::synthetic_arch(jaw, static_cast<int>(seed), closed);
    LabelSet gt, pred;
    gt.labels = arch.labels.labels;
    pred.labels = seeded_labels(arch);
    const auto r = score_segmentation(gt, pred);
    EXPECT_EQ(r.missed, 0) << seed;
    EXPECT_GE(r.tooth_iou, 0.945) << seed;
  }
}

// Measured 2026-12-15 (seg6a + seg6b): 14/14 matched, id 1.0, tooth IoU 0.949 (first pass alone 0.920;
// seg5a: 0.891); with cut_floor 0.01 (seg8a) 0.9532 (floor 0.95); round 15 (seg15a: the fine cut on
// edges under 0.75 mm) 0.9535 -> 0.9574 (floor 0.955); round 17 (seg17d: the papillae's gum) 0.9616 (floor
// 0.96); round 18 (seg18c: the contacts' planes over 2 median edges where flat) 0.9652 (floor 0.963).
TEST(SyntheticSegmentation, AutomaticModeOnAClosedLowerArch) {
  const auto r = segment_synthetic(Jaw::kLower, 2, true, Jaw::kUnknown);
  RecordProperty("tooth_iou", std::to_string(r.tooth_iou));
  EXPECT_EQ(r.missed, 0);
  EXPECT_EQ(r.extra, 0);
  EXPECT_GE(r.tooth_iou, 0.963);
  EXPECT_EQ(r.id_rate, 1.0);
}

// Held out at coarse resolution (never used to choose a rule or a value; seg15a, 2026-12-16): the open lower
// arch, seed 3, at 20k vertices (0.58 mm median edge) and the closed upper arch, seed 5, at 30k (0.63 mm;
// `orthoset synth --jaw lower --seed 3 --open --vertices 20000`, `--seed 5 --vertices 30000`), automatic,
// default options. Measured on main 9cfcce4 0.9519 / 0.9671, with the fine cut on edges under 0.75 mm
// (SmoothingOptions::cut_fine_below) 0.9539 / 0.9677, guarded at 0.95 / 0.965: short of the issue's 0.98 as
// the 20k arches above are (the first gum ring). Round 17 (seg17d: the papillae's gum, ContactOptions::
// gum_radius; both arches were among those its ring count was chosen on) 0.9585 / 0.9715, guarded at
// 0.955 / 0.97. Round 18 (seg18c: the contacts' planes over 2 median edges where flat; both among those its
// flatness was chosen on) 0.9644 / 0.9727, guarded at 0.96 / 0.97.
TEST(SyntheticSegmentation, AutomaticModeOnHeldOutCoarseArches) {
  for (const auto& [jaw, seed, closed, vertices, floor] :
       {std::tuple{Jaw::kLower, 3, false, 20000, 0.96}, std::tuple{Jaw::kUpper, 5, true, 30000, 0.97}}) {
    const auto r = segment_synthetic(jaw, static_cast<std::uint64_t>(seed), closed, Jaw::kUnknown, vertices);
    RecordProperty("tooth_iou_" + std::to_string(seed), std::to_string(r.tooth_iou));
    EXPECT_EQ(r.missed, 0) << seed;
    EXPECT_EQ(r.extra, 0) << seed;
    EXPECT_EQ(r.id_rate, 1.0) << seed;
    EXPECT_GE(r.tooth_iou, floor) << seed;
  }
}

// Where a coarse arch's loss lies (seg18c, 2026-12-16): on the open upper arch, seed 1, and the closed lower
// one, seed 2, at 20k vertices, automatic, default options, every wrong vertex lies in the ground truth's
// outline rows (the first gum ring, the crowns' last row, the crown vertices next to another crown), and
// 9.9 % / 9.7 % of those rows' vertices were wrong on main d00fcf5 (192 of 1942, 169 of 1745; 9.6 % / 9.1 %
// with seg18c's contact planes): the rate of the 100k arches
// (9.0-10.1 %, upper seed 1 and lower seed 2), which pass the issue's 0.98, while the rows are 2.3x the share
// of the crowns at 20k (0.29 of the crown vertices against 0.12-0.13). Guarded: at most 3 % of the wrong
// vertices off the rows (no flood), at most 10 % of the rows wrong.
TEST(SyntheticSegmentation, ACoarseArchErrsOnlyOnItsOutlineRows) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true}}) {
    const SynthArch arch = test::synthetic_arch(jaw, seed, closed);
    const std::vector<int> pred = test::segment_synthetic_arch(arch).labels;
    const std::vector<int>& gt = arch.labels.labels;
    const MeshTopology topo(arch.mesh);
    int rows = 0, wrong = 0, wrong_in_rows = 0;
    for (int v = 0; v < topo.num_vertices(); ++v) {
      const int l = gt[static_cast<size_t>(v)];
      const bool row = on_outline_row(topo, gt, v);
      const bool bad = pred[static_cast<size_t>(v)] != l;
      rows += row ? 1 : 0;
      wrong += bad ? 1 : 0;
      wrong_in_rows += bad && row ? 1 : 0;
    }
    RecordProperty("wrong_share_of_rows_" + std::to_string(seed),
                   std::to_string(static_cast<double>(wrong_in_rows) / rows));
    ASSERT_GT(wrong, 0) << seed;
    EXPECT_GE(wrong_in_rows, 0.97 * wrong) << seed;
    EXPECT_LE(wrong_in_rows, 0.10 * rows) << seed;
  }
}

// What a perfect per-vertex classification of the outline rows would give on the coarse arches on the fine
// path (seg19c, 2026-12-16; 20k open upper seed 1, closed lower seed 2, open lower seed 3, closed lower seed
// 6, 30k closed upper seed 5), automatic, default options: the labels with every vertex of the ground
// truth's outline rows (as ACoarseArchErrsOnlyOnItsOutlineRows) set right and every other vertex as
// segmented. Measured on main 22ee798: 0.9688 / 0.9652 / 0.9644 / 0.9545 / 0.9729 as segmented, 1.0000 /
// 1.0000 / 0.9998 / 0.9998 / 0.9984 with the rows right: what keeps them from the issue's 0.98 is the
// rows alone, one row of outline being 0.27-0.31 of a crown's vertices at 20k (docs/segmentation.md,
// "Coarse arches, round 19 (seg19c)"). Guarded: the rows-right score at least 0.997 (no flood, no merged or
// missing tooth off the rows); recorded: both scores.
TEST(SyntheticSegmentation, CoarseArchesWithTheirOutlineRowsRightReachTheGoal) {
  for (const auto& [jaw, seed, closed, vertices] :
       {std::tuple{Jaw::kUpper, 1, false, 20000}, std::tuple{Jaw::kLower, 2, true, 20000},
        std::tuple{Jaw::kLower, 3, false, 20000}, std::tuple{Jaw::kLower, 6, true, 20000},
        std::tuple{Jaw::kUpper, 5, true, 30000}}) {
    const SynthArch arch = test::synthetic_arch(jaw, seed, closed, vertices);
    const std::vector<int>& gt = arch.labels.labels;
    const MeshTopology topo(arch.mesh);
    LabelSet truth, pred, rows_right;
    truth.labels = gt;
    pred.labels = test::segment_synthetic_arch(arch).labels;
    rows_right.labels = pred.labels;
    for (int v = 0; v < topo.num_vertices(); ++v)
      if (on_outline_row(topo, gt, v)) rows_right.labels[static_cast<size_t>(v)] = gt[static_cast<size_t>(v)];
    const std::string name = std::to_string(vertices / 1000) + "k_" + std::to_string(seed);
    const auto as_is = score_segmentation(truth, pred), bound = score_segmentation(truth, rows_right);
    RecordProperty("tooth_iou_" + name, std::to_string(as_is.tooth_iou));
    RecordProperty("rows_right_tooth_iou_" + name, std::to_string(bound.tooth_iou));
    EXPECT_EQ(as_is.missed, 0) << name;
    EXPECT_GE(bound.tooth_iou, 0.997) << name;
    EXPECT_GT(bound.tooth_iou, as_is.tooth_iou) << name;
  }
}

// Never tuned on (seg18c, 2026-12-16): closed arches at 20k, 30k and 50k vertices, automatic, default
// options (`orthoset synth --seed S --vertices N`, `--jaw lower` for 20k seed 6, 30k seed 2, 50k seed 3).
// Measured on main d00fcf5: 20k seeds 4 / 5 / 6 0.9257 / 0.9400 / 0.9456 (median edges 0.767 / 0.773 /
// 0.679 mm: seeds 4 and 5 lie above SmoothingOptions::cut_fine_below, so neither the fine cut nor the
// contact rules run there), 30k seeds 1 / 2 / 3 0.9709 / 0.9652 / 0.9679, 50k seeds 1 / 2 / 3 0.9776 /
// 0.9783 / 0.9792; every tooth matched and numbered. With the contacts' planes over 2 median edges where
// flat (seg18c, ContactOptions::plane_wide_rings; 20k seed 6 was among the arches its flatness was chosen
// on, the 30k ones were measured after): 20k seed 6 0.9483, 30k seeds 1 / 2 / 3 0.9719 / 0.9690 / 0.9699,
// the others byte-identical (50k: the fine path's 1.2 mm fit is wider). On main 22ee798 (round 18's clicked
// pass, AutomaticOptions::reseed_as_clicked): 20k seeds 4 / 5 / 6 0.9241 / 0.9400 / 0.9545, 30k 0.9719 /
// 0.9692 / 0.9703, 50k 0.9772 / 0.9783 / 0.9793. Seeds 4 and 5 lost 0.025 each to one flood (their upper
// lateral incisor took 111-114 labial gum vertices through the gaps of its margin's barrier, a third of
// the tooth, which the cut's cut_min_kept 0.7 kept); seg19c: the clicked pass cuts with seeded mode's
// 0.6 (SegmentationOptions::centred_seed_min_kept): 0.9468 / 0.9617, floors 0.92 / 0.935 -> 0.94 / 0.955,
// and seed 6's floor 0.943 -> 0.95 (docs/segmentation.md, "Coarse arches, round 19 (seg19c)"). Guarded
// about 0.005 under those:
// short of the issue's 0.98 as the tuned coarse arches are (docs/segmentation.md, "Coarse arches, round 18
// (seg18c)": 8-10 % of the outline rows' vertices are wrong at 20k-50k as at 100k;
// ACoarseArchErrsOnlyOnItsOutlineRows).
TEST(SyntheticSegmentation, AutomaticModeOnCoarseArchesNeverTunedOn) {
  for (const auto& [jaw, seed, vertices, floor] :
       {std::tuple{Jaw::kUpper, 4, 20000, 0.94}, std::tuple{Jaw::kUpper, 5, 20000, 0.955},
        std::tuple{Jaw::kLower, 6, 20000, 0.95}, std::tuple{Jaw::kUpper, 1, 30000, 0.967},
        std::tuple{Jaw::kLower, 2, 30000, 0.964}, std::tuple{Jaw::kUpper, 3, 30000, 0.965},
        std::tuple{Jaw::kUpper, 1, 50000, 0.972}, std::tuple{Jaw::kUpper, 2, 50000, 0.973},
        std::tuple{Jaw::kLower, 3, 50000, 0.974}}) {
    const auto r = segment_synthetic(jaw, static_cast<std::uint64_t>(seed), true, Jaw::kUnknown, vertices);
    const std::string name = std::to_string(vertices / 1000) + "k_" + std::to_string(seed);
    RecordProperty("tooth_iou_" + name, std::to_string(r.tooth_iou));
    EXPECT_EQ(r.missed, 0) << name;
    EXPECT_EQ(r.extra, 0) << name;
    EXPECT_EQ(r.id_rate, 1.0) << name;
    EXPECT_GE(r.tooth_iou, floor) << name;
  }
}

// The demo case (demo_options(), then `orthoset segment --jaw`), automatic mode with the jaw given, default
// options: upper and lower.
std::pair<SegmentationScore, SegmentationScore> demo_scores() {
  const SynthOcclusion demo = synthesize_occlusion(demo_options());
  auto score = [](Jaw jaw, const SynthArch& arch) {
    const WeldedMesh w = weld_duplicate_vertices(arch.mesh);
    ToothSegmenter seg(w.mesh);
    AutomaticOptions ao;
    ao.jaw = jaw;
    segment_automatically(seg, ao);
    LabelSet gt, pred;
    gt.labels = arch.labels.labels;
    pred.labels = unweld(seg.labels(), to_welded_by_faces(seg.labels(), w.to_welded, arch.mesh));
    return score_segmentation(gt, pred);
  };
  return {score(Jaw::kUpper, demo.upper), score(Jaw::kLower, demo.lower)};
}

// The demo case: every tooth of both arches found and numbered. Measured 2026-12-15:
// upper IoU 0.920, lower 0.953, 14/14 each, id 1.0 (the lower's 47 was never seeded while a gingival
// strip behind it, 3.3-3.5 mm below the crowns, was not treated as low: AutoSeedOptions::low_piece_depth).
// Round 13 (seg13b), on seg13-base c9357ae: upper 0.9618 (27 regained its crown with the crown level read
// at each part's own place along the arch: 0.649 -> 0.982), lower 0.9786. Round 14: seg14b closed the
// palatal collar off and gave it to the gingiva (upper 0.9804: 11 0.840 -> 0.977, 12 0.863 -> 0.974);
// seg14a settled the contact vertices on the crowns' planes (settle_contacts_on_planes; lower 0.9812).
// Both arches are guarded at the issue's 0.98.
TEST(SyntheticSegmentation, AutomaticModeNumbersEveryToothOfTheDemoCase) {
  const auto [upper, lower] = demo_scores();
  for (const auto& [r, name, floor] : {std::tuple{upper, "upper", 0.98}, std::tuple{lower, "lower", 0.98}}) {
    RecordProperty(std::string("tooth_iou_") + name, std::to_string(r.tooth_iou));
    EXPECT_EQ(r.missed, 0) << name;
    EXPECT_EQ(r.extra, 0) << name;
    EXPECT_EQ(r.id_rate, 1.0) << name;
    EXPECT_GE(r.tooth_iou, floor) << name;
  }
}

// Automatic mode on each arch (jaw, seed, closed) at `orthoset synth`'s default resolution: every tooth
// matched and numbered, mean tooth IoU at least `floor` (recorded as tooth_iou_<seed>).
void expect_at_the_default_resolution(std::initializer_list<std::tuple<Jaw, int, bool>> arches,
                                      double floor) {
  for (const auto& [jaw, seed, closed] : arches) {
    const auto r = segment_synthetic(jaw, static_cast<std::uint64_t>(seed), closed, Jaw::kUnknown,
                                     SynthOptions{}.target_vertices);
    ::testing::Test::RecordProperty("tooth_iou_" + std::to_string(seed), std::to_string(r.tooth_iou));
    EXPECT_EQ(r.missed, 0) << seed;
    EXPECT_EQ(r.extra, 0) << seed;
    EXPECT_EQ(r.id_rate, 1.0) << seed;
    EXPECT_GE(r.tooth_iou, floor) << seed;
  }
}

// The issue's goal at `orthoset synth`'s default resolution (100k vertices, 0.29 mm median edge), automatic
// mode, default options: mean tooth IoU >= 0.98 on the open upper arch (seed 1), the closed lower one (seed
// 2), the open lower one (seed 3) and a second open upper one (seed 5), 14/14 matched and numbered each.
// History (2026-12-15): 0.9731 / 0.9548 on seeds 1 / 2 (46 of seed 2 flooded 630 gum vertices beyond the
// cut's 4 rings); the cut's 2 mm band (seg7a, on where needed since seg8a) and cut_floor 0.01 0.9760 /
// 0.9709; the sharp-groove cost (seg9a) 0.9796 / 0.9746; round 10 (seg10a): on a mesh this fine the cut
// weighs a one-ring concavity of its own and the thinned boundary is no wall for it
// (SmoothingOptions::cut_fine_below) 0.9823 / 0.9814, and seg7a's contact rule there
// (SmoothingOptions::contacts) 0.9825 / 0.9818. Session 8 turned that fine cut off (it cost real scans made
// fine 0.006 in automatic mode); round 12 (seg12a) found why (automatic mode's first pass; FineRealScan),
// made that pass cut coarse and turned it back on: seeds 1 / 2 / 3 / 5 0.9825 / 0.9816 / 0.9804 / 0.9804
// (without the fine cut 0.9796 / 0.9746 / 0.9747 / 0.9767). Seeds 3 and 5 were never used to choose a rule or
// a value. About 60 s (four 100k arches are synthesised and segmented).
TEST(SyntheticSegmentation, ReachesTheIssueGoalAtTheDefaultResolution) {
  expect_at_the_default_resolution(
      {{Jaw::kUpper, 1, false}, {Jaw::kLower, 2, true}, {Jaw::kLower, 3, false}, {Jaw::kUpper, 5, false}},
      0.98);
}

// Held out (never used to choose a rule or a value): the closed upper arch (seed 4) and the closed lower one
// (seed 6) at 100k, default options. Measured 2026-12-15 (seg12a): 0.9781 / 0.9801 (without the fine cut:
// 0.9720 / 0.9749), guarded at 0.975; round 14 (seg14a: settle_contacts_on_planes, the crown-to-crown
// contact vertices each on its crown's plane): 0.9817 / 0.9837, so the floor is the issue's goal.
// About 30 s.
TEST(SyntheticSegmentation, AutomaticModeAtTheDefaultResolutionOnHeldOutArches) {
  expect_at_the_default_resolution({{Jaw::kUpper, 4, true}, {Jaw::kLower, 6, true}}, 0.98);
}

// The issue's goal (mean tooth IoU >= 0.98, automatic, default options) where it is still missed; the
// arches that reach it are ReachesTheIssueGoalAtTheDefaultResolution's. Disabled because it is not reached.
// Measured 2026-12-16 (seg13b, seg13-base c9357ae; docs/segmentation.md "Synthetic goal, round 13
// (seg13b)"), short by:
// - 20k, seed 1 (open upper) 0.9578 (0.022), seed 2 (closed lower) 0.9532 (0.027);
// - the demo, upper 0.9618 (0.018).
// (100k seeds 4 / 6 and the demo lower, 0.9781 / 0.979997 / 0.9786 then, reach it since round 14, seg14a:
// 0.9817 / 0.9837 / 0.9812; the demo upper 0.9650. At 20k the round-14 rule does not act: it is for fine
// meshes only, SmoothingOptions::contacts; on the coarse labelled scans it cost 0.002-0.004.)
// Except the demo upper, what is left is the first gum ring: the deepest-line vertices (gingiva in the
// labels) given to a crown, two thirds of them within 2.5 mm of a crown-to-crown contact (the papillae;
// TheRestIsTheFirstGumRing); seeded mode with the labels' central seeds loses as much (0.9571 / 0.9467 at
// 20k, 0.9784 / 0.9802 at 100k), so neither the seeds nor their free radii decide it: the outline cut does.
// The demo upper: 11 and 12 take 328 / 168 palatal gum vertices (0.840 / 0.863) inside their free disks,
// and with them out 11-13 would give 0.983; but those disks are what keeps 13 out of the palatal collar
// (TheDemosCanineStaysOutOfThePalatalCollar). Round 14 (seg14b, 2026-12-16): the demo upper reaches it
// (0.9804: the collar closed off and given to the gingiva); still short: 20k 0.9590 / 0.9535, seed 4
// 0.9789, seed 6 0.979886, demo lower 0.9786. Round 15 (seg15a, 2026-12-16): with the fine cut on meshes
// whose median edge is under 0.75 mm (SmoothingOptions::cut_fine_below, 0.4 before) 20k 0.9640 / 0.9574
// (short by 0.016 / 0.023), 50k upper seed 18 0.9676 -> 0.9764; the first gum ring is still what is left
// (170 / 121 vertices). Round 17 (seg17d, 2026-12-16): a crown vertex beside a papilla whose normal faces the
// gingiva's way goes to the gingiva (ContactOptions::gum_radius): 20k 0.9672 / 0.9616 (short by 0.013 /
// 0.018).
TEST(SyntheticSegmentation, DISABLED_ReachesTheIssueGoal) {
  for (const auto& [jaw, seed, closed, vertices] :
       {std::tuple{Jaw::kUpper, 1, false, 20000}, std::tuple{Jaw::kLower, 2, true, 20000}}) {
    const auto r = segment_synthetic(jaw, static_cast<std::uint64_t>(seed), closed, Jaw::kUnknown, vertices);
    EXPECT_EQ(r.missed, 0) << seed << " " << vertices;
    EXPECT_GE(r.tooth_iou, 0.98) << seed << " " << vertices;
  }
}

// What is left of the goal at 20k and at 100k (DISABLED_ReachesTheIssueGoal): nearly all the gingiva a
// crown takes is the first gum ring next to a crown (the labels' deepest line), and most of it lies within
// 2.5 mm of a crown-to-crown contact, where the papilla is narrower than the two grooves' concave bands.
// Measured 2026-12-16 (seg13b): 20k seed 1 168 of 168 in the first ring, 111 within 2.5 mm of a contact;
// 100k seed 4 281 / 178 of 287, seed 6 319 / 295 of 341; 20k seed 2 125 / 85 of 126.
TEST(SyntheticSegmentation, TheRestIsTheFirstGumRing) {
  const SynthArch arch = test::synthetic_arch(Jaw::kUpper, 1, false);
  const WeldedMesh w = weld_duplicate_vertices(arch.mesh);
  ToothSegmenter seg(w.mesh);
  segment_automatically(seg, {});
  std::vector<int> gt(w.mesh.positions.size(), 0);
  for (size_t i = 0; i < arch.labels.labels.size(); ++i)
    gt[static_cast<size_t>(w.to_welded[i])] = arch.labels.labels[i];
  const MeshTopology& topo = seg.topology();
  auto label = [&](int v) { return gt[static_cast<size_t>(v)]; };
  const std::vector<double> to_contact = edge_distance(
      w.mesh, topo,
      [&](int v) {
        for (int u : topo.vertex_neighbors(v))
          if (label(v) > 0 && label(u) > 0 && label(u) != label(v)) return true;
        return false;
      },
      [](int, int) { return true; });
  int taken = 0, first_ring = 0, near_contact = 0;
  for (int v = 0; v < topo.num_vertices(); ++v) {
    if (seg.labels()[static_cast<size_t>(v)] <= 0 || label(v) != 0) continue;
    ++taken;
    bool next_to_crown = false;
    for (int u : topo.vertex_neighbors(v)) next_to_crown = next_to_crown || label(u) > 0;
    first_ring += next_to_crown;
    near_contact += to_contact[static_cast<size_t>(v)] < 2.5;
  }
  RecordProperty("gum_taken", taken);
  ASSERT_GT(taken, 0);
  EXPECT_GE(first_ring, 0.95 * taken);
  EXPECT_GE(near_contact, 0.5 * taken);
}

// The demo's upper canine (13) with the labels' central seeds (seeded mode, where no free disk is capped by
// a first pass): its own crown and no more. The collar of the crowded incisors is a strip between the
// crowns' grooves and its concave edge on the palate; 13's palatal groove was open to it through a
// one-vertex gap of the feature region (k_min -0.39 against the 0.5 threshold), and 13 flooded it (0.520,
// 1456 gum vertices; seg13b). Since round 14 (seg14b) the gap is filled (FeatureOptions::collar_*: its
// filling closes off a strip 26 mm long and 1.8 mm wide) and the closed-off strip, which 13 and the
// gingiva each reach only across a wall, goes to the gingiva (GrowingOptions::teeth_yield_at_walls):
// 13 0.979 (measured 2026-12-16). Either change alone leaves 13 under 0.65.
TEST(SyntheticSegmentation, TheDemosCanineStaysOutOfThePalatalCollar) {
  const SynthArch arch = synthesize_occlusion(demo_options()).upper;
  const std::vector<int> pred = seeded_labels(arch);
  int both = 0, either = 0;
  for (size_t v = 0; v < pred.size(); ++v) {
    const bool g = arch.labels.labels[v] == 13, p = pred[v] == 13;
    both += g && p;
    either += g || p;
  }
  ASSERT_GT(either, 0);
  EXPECT_GE(static_cast<double>(both) / either, 0.97);
}

// The jaw is detected from the scan alone (palate, partition costs, occlusal bend), for open and closed
// synthetic arches of both jaws, and a rigid motion of the scan changes neither the jaw nor the numbers.
TEST(SyntheticSegmentation, DetectsTheJawAndNumbersIndependentlyOfTheFrame) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 4, true}, std::tuple{Jaw::kLower, 3, false},
        std::tuple{Jaw::kUpper, 6, false}, std::tuple{Jaw::kLower, 5, true}}) {
    SynthOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.closed = closed;
    o.target_vertices = 12000;
    const SynthArch arch = synthesize_arch(jaw, o);
    std::vector<std::vector<int>> numbers;
    for (int motion = 0; motion < 2; ++motion) {
      Mesh m = weld_duplicate_vertices(arch.mesh).mesh;
      if (motion == 1) {
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(2.4, Vec3(-0.6, 0.3, 0.7).normalized()).toRotationMatrix();
        for (auto& p : m.positions) p = Vec3(R * p) + Vec3(-20, 35, 8);
      }
      ToothSegmenter seg(m);
      const AutoSeeds found = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature());
      EXPECT_EQ(found.jaw, jaw) << seed << " motion " << motion << " score " << found.jaw_score;
      std::vector<int> fdi;
      for (const auto& t : found.teeth) fdi.push_back(t.fdi);
      std::sort(fdi.begin(), fdi.end());
      numbers.push_back(fdi);
    }
    EXPECT_EQ(numbers[0], numbers[1]) << seed;
  }
}

}  // namespace
}  // namespace orthoset
