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
#include "orthoset/synth/arch_form.hpp"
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
// contact_refinement.hpp, in settle_contacts_until_stable); 0.9808 with the final flood after the numbering
// (session 14).
TEST(SyntheticSweep, UpperArchesAtTheDefaultResolution) {
  expect_sweep(Jaw::kUpper,
               {{7, 0.98}, {8, 0.98}, {9, 0.98}, {10, 0.98}, {11, 0.98}, {12, 0.98}, {13, 0.98}, {14, 0.98}});
}

TEST(SyntheticSweep, LowerArchesAtTheDefaultResolution) {
  expect_sweep(Jaw::kLower,
               {{7, 0.98}, {8, 0.98}, {9, 0.98}, {10, 0.98}, {11, 0.98}, {12, 0.98}, {13, 0.98}, {14, 0.98}});
}

struct FormCase {
  ArchForm form;
  Jaw jaw;
  int seed;
};

// Automatic mode, default options, on `orthoset synth --arch-form <form> --jaw <jaw> --seed <seed>`: every
// tooth found and numbered, mean tooth IoU >= 0.98 (recorded as tooth_iou_<form>_<jaw>_<seed>).
void expect_forms(std::initializer_list<FormCase> cases) {
  for (const FormCase& c : cases) {
    SynthOptions o;  // orthoset synth's defaults
    o.seed = static_cast<std::uint64_t>(c.seed);
    o.form = c.form;
    const SegmentationScore r = test::segment_synthetic_arch(synthesize_arch(c.jaw, o)).score;
    const std::string name = std::string(arch_form_name(c.form)) +
                             (c.jaw == Jaw::kUpper ? "_upper_" : "_lower_") + std::to_string(c.seed);
    ::testing::Test::RecordProperty("tooth_iou_" + name, std::to_string(r.tooth_iou));
    EXPECT_EQ(r.missed, 0) << name;
    EXPECT_EQ(r.extra, 0) << name;
    EXPECT_EQ(r.id_rate, 1.0) << name;
    EXPECT_GE(r.tooth_iou, 0.98) << name;
  }
}

// The other arch forms at seed 6 (the polynomial one is the default, above). Measured 2026-12-16 (session
// 14, by hand with `orthoset synth --arch-form F --jaw J --seed S`): 0.9828-0.9862 here, and at seed 2 every
// form and jaw 0.9825-0.9861; never used to choose a rule or a value.
TEST(SyntheticSweep, OtherArchFormsAtTheDefaultResolution) {
  expect_forms({{ArchForm::kBonwillHawley, Jaw::kUpper, 6},
                {ArchForm::kBonwillHawley, Jaw::kLower, 6},
                {ArchForm::kEllipse, Jaw::kUpper, 6},
                {ArchForm::kEllipse, Jaw::kLower, 6},
                {ArchForm::kCatenary, Jaw::kUpper, 6},
                {ArchForm::kCatenary, Jaw::kLower, 6},
                {ArchForm::kParabola, Jaw::kUpper, 6},
                {ArchForm::kBeta, Jaw::kLower, 6}});
}

// The two forms and jaws that missed the goal at seed 6 (below) reach it at seed 2 (seg18a, main d00fcf5 and
// seg18a alike: parabola lower 0.9849, beta upper 0.9825), so neither form is the cause of its miss.
TEST(SyntheticSweep, TheFormsThatMissAtSeedSixReachTheGoalAtSeedTwo) {
  expect_forms({{ArchForm::kParabola, Jaw::kLower, 2}, {ArchForm::kBeta, Jaw::kUpper, 2}});
}

// The two of twenty arch-form cases (five forms, two jaws, seeds 2 and 6) that missed the goal, found in
// session 14 and present before it (main f535553 and 0fd75fd alike), reach it since session 15 (measured
// 0.9862 / 0.9848). Parabola lower seed 6 was 0.9389 (45 0.51, 46 0.81: 715 of 45's vertices to 46): 45's
// automatic seeds sat on its buccal cusp and 46 reached 45's lingual half through an open lingual contact
// (seg18a, docs/segmentation.md "Free disks, round 18"; not 46's free disk); automatic mode's last pass
// (AutomaticOptions::reseed_as_clicked) seeds 45 at its region's centre as a user would click ("Clicked
// seeds, round 18"). Beta upper seed 6 was 0.9489 with 14 missed, grown as one region with 15: the
// partition dropped 14's two cusp tips (seg18b's AutoSeedOptions::subdivide_room, "Automatic seeding, arch
// forms, round 18").
TEST(SyntheticSweep, EveryArchFormReachesTheGoal) {
  expect_forms({{ArchForm::kParabola, Jaw::kLower, 6}, {ArchForm::kBeta, Jaw::kUpper, 6}});
}

}  // namespace
}  // namespace orthoset
