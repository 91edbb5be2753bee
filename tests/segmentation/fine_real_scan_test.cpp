// Real scans made fine: the labelled 16k-face scans Loop-subdivided (loop_subdivision.hpp) to the
// resolution of a full intra-oral scan, where the outline cut weighs a one-ring concavity of its own
// (SmoothingOptions::cut_fine_below, seg10a). docs/segmentation.md, "Outline precision, round 10
// (seg10a)", "Validated on subdivided real scans" has the measurement (16 scans, both modes).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "loop_subdivision.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/boundary_smoothing.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

double median_edge(const Mesh& m) {
  std::vector<double> e;
  for (const auto& f : m.faces)
    for (size_t k = 0; k < 3; ++k)
      e.push_back(
          (m.positions[static_cast<size_t>(f[k])] - m.positions[static_cast<size_t>(f[(k + 1) % 3])]).norm());
  const auto mid = e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2);
  std::nth_element(e.begin(), mid, e.end());
  return *mid;
}

test::LabelledMesh subdivided_scan(const std::string& id, int levels, test::SplitLabel rule) {
  test::LabelledMesh m{read_mesh(test::scans_dir() / (id + ".ply")),
                       read_labels(test::scans_dir() / (id + ".json")).labels};
  for (int l = 0; l < levels; ++l) m = test::loop_subdivide(m, rule);
  return m;
}

// One level: 4x the faces, V + E vertices, still closed; old vertices keep their label, edge vertices take
// their ends' label where they agree, the smaller / larger / either one where they differ.
TEST(LoopSubdivision, QuadruplesTheFacesAndCarriesTheLabels) {
  test::LabelledMesh in{test::icosphere(2, 10.0), {}};
  for (const Vec3& p : in.mesh.positions) in.labels.push_back(p.z() > 0 ? 11 : 0);
  const auto small = test::loop_subdivide(in, test::SplitLabel::kSmaller);
  const auto large = test::loop_subdivide(in, test::SplitLabel::kLarger);
  const auto half = test::loop_subdivide(in, test::SplitLabel::kHalf);
  EXPECT_EQ(small.mesh.faces.size(), 4 * in.mesh.faces.size());
  const size_t edges = 3 * in.mesh.faces.size() / 2;
  ASSERT_EQ(small.mesh.positions.size(), in.mesh.positions.size() + edges);
  EXPECT_TRUE(boundary_loops(small.mesh, MeshTopology(small.mesh)).empty());
  EXPECT_NEAR(median_edge(small.mesh), 0.5 * median_edge(in.mesh), 0.1 * median_edge(in.mesh));
  int differ = 0, half_tooth = 0;
  for (size_t v = 0; v < small.labels.size(); ++v) {
    if (v < in.labels.size()) {
      EXPECT_EQ(small.labels[v], in.labels[v]);
      EXPECT_EQ(large.labels[v], in.labels[v]);
    }
    EXPECT_LE(small.labels[v], half.labels[v]);
    EXPECT_LE(half.labels[v], large.labels[v]);
    if (small.labels[v] != large.labels[v]) ++differ, half_tooth += half.labels[v] == 11;
  }
  ASSERT_GT(differ, 20);  // the edges across the equator
  EXPECT_GT(half_tooth, differ / 4);
  EXPECT_LT(half_tooth, 3 * differ / 4);
}

// A labelled real scan (median edge 0.78 mm) takes the coarse path; subdivided twice (256k faces, 0.19 mm,
// like the 213k-face unlabelled full-resolution scan's 0.165 mm) it takes the fine one.
TEST(FineRealScan, TwoLoopLevelsPutARealScanOnTheFinePath) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto coarse = subdivided_scan("iosseg-093-lower", 0, test::SplitLabel::kHalf);
  const auto fine = subdivided_scan("iosseg-093-lower", 2, test::SplitLabel::kHalf);
  EXPECT_GT(median_edge(coarse.mesh), 0.6);
  EXPECT_LT(median_edge(fine.mesh), 0.25);
  SmoothingOptions on;  // the fine cut is off by default; seg10a's gate
  on.cut_fine_below = 0.4;
  EXPECT_TRUE(cut_concavity(coarse.mesh, on).empty());
  EXPECT_EQ(cut_concavity(fine.mesh, on).size(), fine.mesh.positions.size());
  EXPECT_TRUE(cut_concavity(fine.mesh).empty());
}

// DISABLED: the fine-mesh cut is worse than the coarse one on real scans made fine, in automatic mode
// (measured on 16 scans subdivided twice, labels carried with SplitLabel::kHalf: mean tooth IoU 0.9022
// with the rule, 0.9086 with cut_fine_below = 0; here iosseg-061-lower 0.8822 vs 0.9196 and
// iosseg-093-lower 0.8829 vs 0.9058: a neighbour takes a fifth of a crown). Neither the contact rule
// (off: no change), the thinned boundary kept as a wall between two teeth (0.9023) nor a 10 % bound on
// what one cut may move (0.8916) fixes it. So the fine cut is off by default (cut_fine_below 0); this
// compares it turned on (0.4 mm, seg10a's value) with off. Enable once the fine path is no worse here.
TEST(FineRealScan, DISABLED_TheFineCutIsNoWorseInAutomaticMode) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-061-lower", "iosseg-093-lower"}) {
    const auto fine = subdivided_scan(id, 2, test::SplitLabel::kHalf);
    const WeldedMesh w = weld_duplicate_vertices(fine.mesh);
    auto automatic = [&](double fine_below) {
      SegmentationOptions o;
      o.smoothing.cut_fine_below = fine_below;
      ToothSegmenter seg(w.mesh, o);
      const Jaw jaw = segment_automatically(seg).jaw;
      LabelSet pred{unweld(seg.tooth_labels(jaw).labels, w.to_welded), {}, false};
      return score_segmentation(LabelSet{fine.labels, {}, false}, pred);
    };
    const SegmentationScore on = automatic(0.4), off = automatic(0);
    EXPECT_GE(on.tooth_iou, off.tooth_iou - 0.002) << id;
    EXPECT_LE(on.missed, off.missed) << id;
  }
}

}  // namespace
}  // namespace orthoset
