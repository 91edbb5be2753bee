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
};

struct AutomaticResult {
  ArchFrame frame;
  Jaw jaw = Jaw::kUnknown;  ///< given or detected
  int teeth = 0;            ///< teeth found
};

/// Seeds `segmenter` automatically, segments and numbers the teeth (the segmenter then holds numbered seeds
/// and can be corrected as usual).
AutomaticResult segment_automatically(ToothSegmenter& segmenter, const AutomaticOptions& options = {});

/// Numbers the segmenter's current teeth from their grown regions (after corrections, too).
Jaw renumber_teeth(ToothSegmenter& segmenter, const ArchFrame& frame, Jaw jaw,
                   const NumberingOptions& options = {});

}  // namespace orthoset
