// The concave feature region on a real scan: a cusp ringed by concavity no longer walls off part of its crown
// (the synthetic case is in thinning_test.cpp, beside the other thinned bands).
#include "orthoset/segmentation/feature_region.hpp"

#include <gtest/gtest.h>

#include <map>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// On a real scan: alsh-014C-upper's canine 23 carries a convex patch of 1.6 mm² ringed by concavity,
// whose wall cut the crown in automatic mode (the tooth grown over it: IoU 0.32 against the ground truth
// with holes filled only up to the speck size, 1.5 mm²); with holes under 10 mm² filled it is segmented
// whole (0.87).
TEST(FeatureRegion, ACuspRingNoLongerCutsACrownOnARealScan) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "alsh-014C-upper";
  const Mesh mesh = read_mesh(test::scans_dir() / (id + ".ply"));
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  const WeldedMesh welded = weld_duplicate_vertices(mesh);
  auto iou_of_23 = [&](double min_hole_area) {
    SegmentationOptions o;
    o.feature.min_hole_area = min_hole_area;
    ToothSegmenter seg(welded.mesh, o);
    segment_automatically(seg);
    const std::vector<int> labels = unweld(seg.labels(), welded.to_welded);
    // The tooth grown over GT 23 (its number may differ: this is about the outline, not the numbering).
    std::map<int, int> overlap;
    for (size_t v = 0; v < gt.labels.size(); ++v)
      if (gt.labels[v] == 23 && labels[v] > 0) ++overlap[labels[v]];
    int best = 0, on_23 = 0;
    for (const auto& [fdi, n] : overlap)
      if (n > on_23) best = fdi, on_23 = n;
    int either = 0;
    for (size_t v = 0; v < gt.labels.size(); ++v) either += gt.labels[v] == 23 || labels[v] == best;
    return either > 0 ? static_cast<double>(on_23) / either : 0.0;
  };
  EXPECT_LT(iou_of_23(1.5), 0.5);
  EXPECT_GT(iou_of_23(FeatureOptions{}.min_hole_area), 0.8);
}

}  // namespace
}  // namespace orthoset
