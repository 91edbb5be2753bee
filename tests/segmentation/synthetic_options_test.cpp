// Automatic segmentation of synthetic arches made with `orthoset synth` options the other synthetic tests
// do not cover (third molars, tooth sizes), at the synth default of 100k vertices, default options: the
// issue's goal (mean tooth IoU >= 0.98 in automatic mode) where it is reached, every tooth matched and
// numbered. The cases still short of it are listed in docs/segmentation.md ("Third molars and small teeth,
// round 19 (seg19e)") with their causes. About 10 s per arch idle.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/synth/arch_synth.hpp"
#include "segmentation/synthetic_runs.hpp"

namespace orthoset {
namespace {

// `orthoset synth --jaw <jaw> --seed <seed> --teeth <2 x teeth_per_quadrant> --tooth-scale <scale>`.
SynthArch synth_arch(Jaw jaw, std::uint64_t seed, int teeth_per_quadrant, double tooth_scale = 1.0) {
  SynthOptions o;
  o.seed = seed;
  o.teeth_per_quadrant = teeth_per_quadrant;
  o.tooth_scale = tooth_scale;
  return synthesize_arch(jaw, o);
}

// Every tooth of `arch` matched and numbered, mean tooth IoU >= 0.98 (recorded as tooth_iou_<name>).
void expect_the_goal(const SynthArch& arch, const std::string& name, int teeth) {
  const SegmentationScore r = test::segment_synthetic_arch(arch).score;
  ::testing::Test::RecordProperty("tooth_iou_" + name, std::to_string(r.tooth_iou));
  EXPECT_EQ(r.n_gt_teeth, teeth) << name;
  EXPECT_EQ(r.missed, 0) << name;
  EXPECT_EQ(r.extra, 0) << name;
  EXPECT_EQ(r.id_rate, 1.0) << name;
  EXPECT_GE(r.tooth_iou, 0.98) << name;
}

// Lower arches with third molars (`--teeth 16`). On main 22ee798 seeds 1 / 2 / 4 gave 0.9399 / 0.9384 /
// 0.8906: the seeding found and numbered all 16 crowns, but the 38s and 48s (mean k_min -0.10 to -0.12 over
// their regions, weak fissures and smooth sides) went to the gingiva as flat third molars and the 7s were
// grown over both crowns (on seed 4 the clicked pass then made "36" of GT 36 + half of 37 and "37" of GT 38
// + the other half). With AutomaticOptions::flat_molar_crown_share (a third molar with 0.8 of its second
// molar's area keeps its number whatever its k_min): 0.9849 / 0.9823 / 0.9858 (seg19e).
TEST(SyntheticOptions, LowerArchesWithThirdMolarsReachTheGoal) {
  for (const int seed : {1, 2, 4})
    expect_the_goal(synth_arch(Jaw::kLower, static_cast<std::uint64_t>(seed), 8),
                    "lower16_" + std::to_string(seed), 16);
}

// The rule above is what keeps them: with flat_molar_crown_share 0 the lower seed 4 arch loses a third
// molar's number (fewer teeth predicted than the 16 crowns, IoU under the goal).
TEST(SyntheticOptions, WithoutTheSizeRuleALowerThirdMolarGoesToTheGingiva) {
  AutomaticOptions o;
  o.flat_molar_crown_share = 0;
  const SegmentationScore r = test::segment_synthetic_arch(synth_arch(Jaw::kLower, 4, 8), {}, o).score;
  RecordProperty("tooth_iou", std::to_string(r.tooth_iou));
  EXPECT_LT(r.n_pred_teeth, 16);
  EXPECT_LT(r.tooth_iou, 0.98);
}

// An upper arch with third molars (`--teeth 16 --seed 3`: 0.9830, unchanged by the rule) and larger
// teeth (`--tooth-scale 1.15 --jaw lower --seed 9`: 0.9854).
TEST(SyntheticOptions, UpperThirdMolarsAndLargeTeethReachTheGoal) {
  expect_the_goal(synth_arch(Jaw::kUpper, 3, 8), "upper16_3", 16);
  expect_the_goal(synth_arch(Jaw::kLower, 9, 7, 1.15), "lower_scale115_9", 14);
}

}  // namespace
}  // namespace orthoset
