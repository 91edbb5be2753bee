// Segmentation tests' helper: a synthetic arch (orthoset synth) segmented automatically and scored.
// Header-only: only tests/segmentation's *_test.cpp files are compiled into test_segmentation.
#pragma once

#include <utility>
#include <vector>

#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "orthoset/synth/arch_synth.hpp"

namespace orthoset::test {

/// The labels on the arch's own vertices and their score against its ground truth.
struct ScoredLabels {
  std::vector<int> labels;
  SegmentationScore score;
};

/// Segments `arch` automatically, its duplicate vertices welded first (as `orthoset segment` does).
inline ScoredLabels segment_synthetic_arch(const SynthArch& arch, const SegmentationOptions& options = {},
                                           const AutomaticOptions& automatic = {}) {
  const WeldedMesh w = weld_duplicate_vertices(arch.mesh);
  ToothSegmenter seg(w.mesh, options);
  segment_automatically(seg, automatic);
  LabelSet gt, pred;
  gt.labels = arch.labels.labels;
  pred.labels = unweld(seg.labels(), to_welded_by_faces(seg.labels(), w.to_welded, arch.mesh));
  const SegmentationScore score = score_segmentation(gt, pred);
  return {std::move(pred.labels), score};
}

}  // namespace orthoset::test
