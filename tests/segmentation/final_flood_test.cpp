#include "orthoset/segmentation/final_flood.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/segmentation_io.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// A flat n x n grid (edge 1 mm): the test's "tooth" is a disk of radius r around the centre, the "groove" a
// ring of feature vertices at radius groove_radius +- 0.5 mm (an open arc where `gap` is set: x > 0).
struct Grid {
  Mesh mesh;
  int n = 0;
  double radius(size_t v) const {
    const double c = (n - 1) / 2.0;
    const Vec3& p = mesh.positions[v];
    return std::hypot(p.x() - c, p.y() - c);
  }
};

Grid grid(int n) {
  Grid g;
  g.n = n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.mesh.positions.emplace_back(i, j, 0.0);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i;
      g.mesh.faces.push_back({a, a + 1, a + n + 1});
      g.mesh.faces.push_back({a, a + n + 1, a + n});
    }
  return g;
}

std::vector<int> disk(const Grid& g, double r, int fdi) {
  std::vector<int> labels(g.mesh.positions.size(), 0);
  for (size_t v = 0; v < labels.size(); ++v)
    if (g.radius(v) <= r) labels[v] = fdi;
  return labels;
}

std::vector<char> ring(const Grid& g, double r, bool gap) {
  std::vector<char> feature(g.mesh.positions.size(), 0);
  const double c = (g.n - 1) / 2.0;
  for (size_t v = 0; v < feature.size(); ++v)
    if (std::abs(g.radius(v) - r) <= 0.5 && !(gap && g.mesh.positions[v].x() > c)) feature[v] = 1;
  return feature;
}

// A region that ends at the groove has its whole gum outline on or next to it; one grown past the
// groove ends in the open gum (share near 0); a region with no gum outline has no entry.
TEST(FinalFlood, GumOutlineGrooveShareTellsARegionAtItsGrooveFromOneInTheOpenGum) {
  const Grid g = grid(41);
  const MeshTopology topo(g.mesh);
  const std::vector<char> groove = ring(g, 8.0, false);
  const std::map<int, double> at = gum_outline_groove_shares(topo, disk(g, 7.5, 11), groove);
  ASSERT_EQ(at.size(), 1u);
  EXPECT_GT(at.at(11), 0.95);
  const std::map<int, double> past = gum_outline_groove_shares(topo, disk(g, 13.0, 11), groove);
  ASSERT_EQ(past.size(), 1u);
  EXPECT_LT(past.at(11), 0.05);
  std::vector<int> all(g.mesh.positions.size(), 11);
  EXPECT_TRUE(gum_outline_groove_shares(topo, all, groove).empty());
}

// Only the tooth whose region ran off its groove is reported: a tooth that grows within its groove, or
// one that was already off it before by as much, is not; min_share 0 reports none.
TEST(FinalFlood, TeethOffTheirGroovesAreThoseWhoseNewOutlineLeftTheGroove) {
  const Grid g = grid(41);
  const MeshTopology topo(g.mesh);
  const std::vector<char> groove = ring(g, 8.0, true);  // open where x > centre: a weak groove
  const std::vector<int> before = disk(g, 6.0, 21);     // 1.5 mm inside the groove: off it all round
  const std::vector<int> within = disk(g, 7.5, 21);     // grown up to the groove where it is closed
  const std::vector<int> leaked = disk(g, 12.0, 21);    // past it, into the open gum
  const std::map<int, double> share = gum_outline_groove_shares(topo, within, groove);
  EXPECT_NEAR(share.at(21), 0.5, 0.1);  // the open half of the groove
  EXPECT_LT(gum_outline_groove_shares(topo, leaked, groove).at(21), 0.05);
  // From a region as far off the groove as the leaked one, or farther, no tooth is reported.
  EXPECT_TRUE(teeth_off_their_grooves(topo, before, leaked, groove, 0.8).empty());
  EXPECT_TRUE(teeth_off_their_grooves(topo, before, within, groove, 0.8).empty());
  EXPECT_TRUE(teeth_off_their_grooves(topo, within, within, groove, 0.8).empty());
  EXPECT_EQ(teeth_off_their_grooves(topo, within, leaked, groove, 0.8), std::vector<int>{21});
  EXPECT_TRUE(teeth_off_their_grooves(topo, within, leaked, groove, 0.0).empty());
}

std::vector<int> automatic_labels(const std::string& id, const AutomaticOptions& o) {
  const WeldedMesh welded = weld_duplicate_vertices(read_mesh(test::scans_dir() / (id + ".ply")));
  ToothSegmenter seg(welded.mesh);
  segment_automatically(seg, o);
  std::vector<int> out(welded.to_welded.size());
  for (size_t v = 0; v < out.size(); ++v) out[v] = seg.labels()[static_cast<size_t>(welded.to_welded[v])];
  return out;
}

// iosseg-070-upper (round 18): the final flood's centred seed let 17 take its neighbour's crown half and
// the gum beside it past a weak groove (IoU 0.92 -> 0.49, under the 0.5 match: missed 2 -> 3). With the
// groove check 17 keeps its seeds before the flood: found again, every other tooth as matched as before.
TEST(FinalFlood, AToothThatRanOffItsGroovesKeepsItsRegionOnARealScan) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "iosseg-070-upper";
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  // The last pass (reseed_as_clicked) regrows every tooth once more from its centre: off in both runs, so
  // that only the groove check differs between them.
  AutomaticOptions checked;
  checked.reseed_as_clicked = false;
  AutomaticOptions unchecked = checked;
  unchecked.final_flood_groove_share = 0;
  LabelSet off, on;
  off.labels = automatic_labels(id, unchecked), on.labels = automatic_labels(id, checked);
  const SegmentationScore s_off = score_segmentation(gt, off), s_on = score_segmentation(gt, on);
  RecordProperty("tooth_iou_all_unchecked", std::to_string(s_off.tooth_iou_all));
  RecordProperty("tooth_iou_all", std::to_string(s_on.tooth_iou_all));
  EXPECT_LT(s_on.missed, s_off.missed);
  EXPECT_GE(s_on.id_rate, s_off.id_rate);
  EXPECT_GT(s_on.tooth_iou_all, s_off.tooth_iou_all + 0.03);
  EXPECT_GT(s_on.tooth_iou, s_off.tooth_iou - 0.005);
}

// teeth_shrunk_by_a_flood: a tooth that keeps under the share of its vertices is shrunk, filed by where
// most of what it lost went (gingiva or other teeth); one that grows or keeps enough is not.
TEST(FinalFlood, ShrunkTeethAreFiledByWhereTheirRegionWent) {
  //                                 0   1   2   3   4   5   6   7   8   9  10  11
  const std::vector<int> before = {11, 11, 11, 11, 11, 12, 12, 12, 12, 21, 21, 0};
  const std::vector<int> after = {11, 0, 0, 0, 12, 11, 11, 11, 11, 21, 21, 21};
  // 11 keeps 1 of 5 (lost 3 to the gingiva, 1 to 12); 12 keeps none of 4 (all to 11); 21 keeps 2 of 2.
  const ShrunkTeeth shrunk = teeth_shrunk_by_a_flood(before, after, 0.6);
  EXPECT_EQ(shrunk.to_gum, std::vector<int>{11});
  EXPECT_EQ(shrunk.to_teeth, std::vector<int>{12});
  const ShrunkTeeth lenient = teeth_shrunk_by_a_flood(before, after, 0.2);  // 11 keeps 0.2: enough
  EXPECT_TRUE(lenient.to_gum.empty());
  EXPECT_EQ(lenient.to_teeth, std::vector<int>{12});
  const ShrunkTeeth none = teeth_shrunk_by_a_flood(before, before, 1.0);
  EXPECT_TRUE(none.to_gum.empty() && none.to_teeth.empty());
}

// AutomaticOptions::clicked_keep_share on the scans whose teeth the clicked pass shrank (round 19): on
// iosseg-019-lower the end molar 48, seeded at its half-grown region's centre, regrew less of its crown
// (missed); on alsh-013C-upper 13 (numbered 12) was taken by its neighbour with 13's crown shape. With the
// check each is matched again, no tooth is lost elsewhere and the ids do not fall.
TEST(FinalFlood, AToothTheClickedPassShrinksIsSeededAgain) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-019-lower", "alsh-013C-upper"}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    AutomaticOptions unchecked;
    unchecked.clicked_keep_share = 0;
    LabelSet off, on;
    off.labels = automatic_labels(id, unchecked), on.labels = automatic_labels(id, AutomaticOptions{});
    const SegmentationScore s_off = score_segmentation(gt, off), s_on = score_segmentation(gt, on);
    RecordProperty(id + "_tooth_iou_all_unchecked", std::to_string(s_off.tooth_iou_all));
    RecordProperty(id + "_tooth_iou_all", std::to_string(s_on.tooth_iou_all));
    EXPECT_LT(s_on.missed, s_off.missed) << id;
    EXPECT_LE(s_on.extra, s_off.extra) << id;
    EXPECT_GE(s_on.id_rate, s_off.id_rate) << id;
    EXPECT_GT(s_on.tooth_iou_all, s_off.tooth_iou_all + 0.03) << id;
  }
}

}  // namespace
}  // namespace orthoset
