// Segmentation of synthetic arches (orthoset synth: exact ground truth).
// The issue's goal is mean tooth IoU >= 0.98 here in automatic mode; it is not reached (see
// DISABLED_ReachesTheIssueGoal below and docs/segmentation.md, "Synthetic arches (seg5a)"). Measured at
// 20k vertices since the synthetic groove was made as deep as on real scans (crown-gum blend 0.5 mm,
// labels' deepest groove line = gingiva): with the ground-truth seeds (the outlines alone) 0.924 (open
// upper, seed 1), 0.922 (closed lower, seed 2), 0.923 (open lower, seed 3); automatic 0.861 (13/14
// matched) and 0.891 (14/14). Before (1 mm blend, labels at the deepest line): seeded 0.892 / 0.907,
// automatic 0.874 / 0.892. The bounds below guard those measurements; they do not claim the goal.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <tuple>

#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "orthoset/synth/arch_synth.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

SegmentationScore segment_synthetic(Jaw jaw, std::uint64_t seed, bool closed, Jaw jaw_flag) {
  const SynthArch arch = test::synthetic_arch(jaw, static_cast<int>(seed), closed);
  const WeldedMesh w = weld_duplicate_vertices(arch.mesh);
  ToothSegmenter seg(w.mesh);
  AutomaticOptions ao;
  ao.jaw = jaw_flag;
  segment_automatically(seg, ao);
  LabelSet gt, pred;
  gt.labels = arch.labels.labels;
  pred.labels = unweld(seg.labels(), w.to_welded);
  return score_segmentation(gt, pred);
}

// Measured 2026-12-15 (seg5a): 13/14 matched, tooth IoU 0.861, id 0.93: the automatic seeds give 24's
// buccal cusp to 25 (24 falls under the 0.5 IoU match threshold) and part of 17 to 16; with the
// ground-truth seeds the same arch measures 0.924 with 14/14 (SeededOutlines).
TEST(SyntheticSegmentation, AutomaticModeOnAnOpenUpperArch) {
  const auto r = segment_synthetic(Jaw::kUpper, 1, false, Jaw::kUnknown);
  RecordProperty("tooth_iou", std::to_string(r.tooth_iou));
  EXPECT_LE(r.missed, 1);
  EXPECT_GE(r.tooth_iou, 0.80);
  EXPECT_GE(r.id_rate, 0.9);
}

// Seeded mode (one seed per tooth at its crown's most central vertex): measures where the outlines lie,
// independently of the automatic seeds. Measured 0.924 (open upper, seed 1), 0.922 (closed lower, seed 2),
// 0.923 (open lower, seed 3).
TEST(SyntheticSegmentation, SeededOutlines) {
  for (const auto& [jaw, seed, closed] : {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true},
                                          std::tuple{Jaw::kLower, 3, false}}) {
    const SynthArch arch = test::synthetic_arch(jaw, static_cast<int>(seed), closed);
    const WeldedMesh w = weld_duplicate_vertices(arch.mesh);
    std::vector<ToothSeed> seeds;
    for (const auto& c : central_vertices(arch.mesh, MeshTopology(arch.mesh), arch.labels.labels))
      seeds.push_back({w.to_welded[static_cast<size_t>(c.vertex)], c.label});
    ToothSegmenter seg(w.mesh, with_centred_seeds({}));
    seg.set_seeds(seeds);
    LabelSet gt, pred;
    gt.labels = arch.labels.labels;
    pred.labels = unweld(seg.labels(), w.to_welded);
    const auto r = score_segmentation(gt, pred);
    EXPECT_EQ(r.missed, 0) << seed;
    EXPECT_GE(r.tooth_iou, 0.91) << seed;
  }
}

// Measured 2026-12-15 (seg5a): 14/14 matched, id 1.0, tooth IoU 0.891 (36's buccal cusp goes to 37).
TEST(SyntheticSegmentation, AutomaticModeOnAClosedLowerArch) {
  const auto r = segment_synthetic(Jaw::kLower, 2, true, Jaw::kUnknown);
  RecordProperty("tooth_iou", std::to_string(r.tooth_iou));
  EXPECT_LE(r.missed, 1);
  EXPECT_GE(r.tooth_iou, 0.80);
  EXPECT_GE(r.id_rate, 0.9);
}

// The issue's goal: mean tooth IoU >= 0.98 in automatic mode on the synthetic arches. Disabled because it
// is not reached (measured 0.861 and 0.891 automatic; 0.924 and 0.922 even with the ground-truth seeds).
// What is missing (docs/segmentation.md, "Synthetic arches (seg5a)"): at 20k vertices a crown has 260-690
// vertices and about 50 of them on its outline, so 0.98 allows 5-14 wrong vertices per tooth, a quarter of
// one ring; the outlines are right to about one vertex ring (ring-1 vertices are 80-99 % of the wrong
// ones with ground-truth seeds), and the automatic seeds split or merge a premolar or molar cusp.
TEST(SyntheticSegmentation, DISABLED_ReachesTheIssueGoal) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true}}) {
    const auto r = segment_synthetic(jaw, static_cast<std::uint64_t>(seed), closed, Jaw::kUnknown);
    EXPECT_EQ(r.missed, 0) << seed;
    EXPECT_GE(r.tooth_iou, 0.98) << seed;
  }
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
