// Automatic segmentation of synthetic arches (orthoset synth: exact ground truth).
// The goal is mean tooth IoU >= 0.98 here; measured (docs/segmentation.md) before the two
// segmentation branches met: 0.79 on the open upper arch and 0.83 on the closed lower one, all 14 teeth
// found and numbered (jaw detected); with the ground-truth seeds (the outlines alone) 0.869 and 0.883.
// The bounds below guard those measurements; they do not claim the goal.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <tuple>

#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "orthoset/synth/arch_synth.hpp"

namespace orthoset {
namespace {

SegmentationScore segment_synthetic(Jaw jaw, std::uint64_t seed, bool closed, Jaw jaw_flag) {
  SynthOptions o;
  o.seed = seed;
  o.closed = closed;
  o.target_vertices = 20000;
  const SynthArch arch = synthesize_arch(jaw, o);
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

// Measured after both branches met (2026-12-15): 13/14 matched, tooth IoU 0.818, id 0.93: tooth 26's
// flood (four cusp seeds) takes the buccal half of 25 across 25's central fissure, so 25 falls under the
// 0.5 IoU match threshold (the seeds are the same as before the outline work, which had 14/14 at 0.785).
TEST(SyntheticSegmentation, AutomaticModeOnAnOpenUpperArch) {
  const auto r = segment_synthetic(Jaw::kUpper, 1, false, Jaw::kUnknown);
  RecordProperty("tooth_iou", std::to_string(r.tooth_iou));
  EXPECT_LE(r.missed, 1);
  EXPECT_GE(r.tooth_iou, 0.80);
  EXPECT_GE(r.id_rate, 0.9);
}

// Seeded mode (one seed per tooth at its crown's most central vertex): measures where the outlines lie,
// independently of the automatic seeds. Measured 0.869 (open upper, seed 1), 0.883 (closed lower, seed 2).
TEST(SyntheticSegmentation, SeededOutlines) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true}}) {
    SynthOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.closed = closed;
    o.target_vertices = 20000;
    const SynthArch arch = synthesize_arch(jaw, o);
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
    EXPECT_LE(r.missed, 1) << seed;
    EXPECT_GE(r.tooth_iou, 0.85) << seed;
  }
}

TEST(SyntheticSegmentation, AutomaticModeOnAClosedLowerArch) {
  const auto r = segment_synthetic(Jaw::kLower, 2, true, Jaw::kUnknown);
  RecordProperty("tooth_iou", std::to_string(r.tooth_iou));
  EXPECT_LE(r.missed, 1);
  EXPECT_GE(r.tooth_iou, 0.80);
  EXPECT_GE(r.id_rate, 0.9);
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
