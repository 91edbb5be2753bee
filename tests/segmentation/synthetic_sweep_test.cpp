// The goal (mean tooth IoU >= 0.98, automatic mode) on default synthetic arches that were never
// used to choose a rule or a value: `orthoset synth --jaw upper|lower --seed 7..14` at its default options
// (100k vertices, closed plaster model), segmented with the default options. Measured 2026-12-16 (seg15e,
// docs/segmentation.md "Synthetic sweep at the default resolution, round 15"): before that round upper seed
// 10 gave 0.9542 (21 flooded the labial gum band above both centrals, two cells walled off between the
// crowns' grooves and a sharp line 2 mm above them; the wall rule's one level was less than the line's
// extra concavity) and is 0.98 since GrowingOptions::wall_yield_margin. About 60 s (sixteen 100k arches
// are synthesised and segmented).
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <string>

#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/synth/arch_synth.hpp"
#include "segmentation/synthetic_runs.hpp"

namespace orthoset {
namespace {

struct SweepCase {
  int seed;
  double floor;  // the 0.98, or the measured figure where it is not reached (see the case)
};

// Automatic mode, default options, on `orthoset synth --jaw <jaw> --seed <seed>`: every tooth found and
// numbered, mean tooth IoU at least the case's floor (recorded as tooth_iou_<seed>).
void expect_sweep(Jaw jaw, std::initializer_list<SweepCase> cases) {
  for (const SweepCase& c : cases) {
    SynthOptions o;  // orthoset synth's defaults
    o.seed = static_cast<std::uint64_t>(c.seed);
    const SegmentationScore r = test::segment_synthetic_arch(synthesize_arch(jaw, o)).score;
    ::testing::Test::RecordProperty("tooth_iou_" + std::to_string(c.seed), std::to_string(r.tooth_iou));
    EXPECT_EQ(r.missed, 0) << c.seed;
    EXPECT_EQ(r.extra, 0) << c.seed;
    EXPECT_EQ(r.id_rate, 1.0) << c.seed;
    EXPECT_GE(r.tooth_iou, c.floor) << c.seed;
  }
}

// Upper seed 7: 0.9784 (0.9765 before seg16a), short of the goal with no flood. seg16a: its rotated
// premolars meet at flat contact points, where the cut left 15's contact line two or three rows inside 15
// (21 vertices to 14; 24 / 25 alike) and the repeated plane rule (settle_contacts_until_stable) takes them
// back; what is left is the papillae's first gum ring (213 of its 452 wrong vertices; 50 crown-to-crown),
// as on 20k (SyntheticSegmentation.DISABLED_ReachesTheIssueGoal). seg17d: 0.9811, the goal, since a crown
// vertex beside a papilla whose normal faces the gingiva's way goes to the gingiva (release_gum_on_normals,
// contact_refinement.hpp, in settle_contacts_until_stable).
TEST(SyntheticSweep, UpperArchesAtTheDefaultResolution) {
  expect_sweep(Jaw::kUpper,
               {{7, 0.98}, {8, 0.98}, {9, 0.98}, {10, 0.98}, {11, 0.98}, {12, 0.98}, {13, 0.98}, {14, 0.98}});
}

TEST(SyntheticSweep, LowerArchesAtTheDefaultResolution) {
  expect_sweep(Jaw::kLower,
               {{7, 0.98}, {8, 0.98}, {9, 0.98}, {10, 0.98}, {11, 0.98}, {12, 0.98}, {13, 0.98}, {14, 0.98}});
}

}  // namespace
}  // namespace orthoset
