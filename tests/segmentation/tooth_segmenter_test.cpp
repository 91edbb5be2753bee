#include "orthoset/segmentation/tooth_segmenter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/arch_frame.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

struct Scan {
  Mesh mesh;
  LabelSet gt;
};

Scan load(const std::string& id) {
  return {read_mesh(test::scans_dir() / (id + ".ply")), read_label_set(test::scans_dir() / (id + ".json"))};
}

std::vector<ToothSeed> gt_seeds(const Scan& s) {
  std::vector<ToothSeed> out;
  for (const auto& c : central_vertices(s.mesh, MeshTopology(s.mesh), s.gt.labels))
    out.push_back({c.vertex, c.label});
  return out;
}

double tooth_iou(const std::vector<int>& pred, const LabelSet& gt) {
  LabelSet p;
  p.labels = pred;
  return score_segmentation(gt, p).tooth_iou_all;
}

// Seeded mode on real scans of two datasets: every tooth found, and the measured quality holds.
TEST(ToothSegmenter, SeededModeOnRealScans) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-065-lower", "t3ds-013H18FF-upper"}) {
    const Scan s = load(id);
    ToothSegmenter seg(s.mesh, with_centred_seeds({}));
    seg.set_seeds(gt_seeds(s));
    LabelSet p;
    p.labels = seg.labels();
    const auto r = score_segmentation(s.gt, p);
    EXPECT_EQ(r.missed, 0) << id;
    EXPECT_GT(r.tooth_iou, 0.83) << id;  // measured 0.845 (t3ds) and 0.941 (iosseg)
    EXPECT_EQ(r.id_rate, 1.0) << id;
  }
}

TEST(ToothSegmenter, CorrectionsAreIncrementalAndUndoable) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Scan s = load("iosseg-065-lower");
  ToothSegmenter seg(s.mesh);
  const auto seeds = gt_seeds(s);
  seg.set_seeds(seeds);
  const std::vector<int> base = seg.labels();
  // Move a seed to a neighbouring vertex: the incremental result equals a full run with that seed.
  const int v = seeds[3].vertex;
  const int w = seg.topology().vertex_neighbors(v)[0];
  seg.move_seed(3, w);
  auto moved = seeds;
  moved[3].vertex = w;
  ToothSegmenter full(s.mesh);
  full.set_seeds(moved);
  EXPECT_GT(tooth_iou(seg.labels(),
                      [&] {
                        LabelSet l;
                        l.labels = full.labels();
                        return l;
                      }()),
            0.99);
  seg.move_seed(3, v);
  // Paint then undo gives back the previous segmentation; the stroke is recorded.
  const std::vector<int> before = seg.labels();
  seg.paint({s.mesh.positions[static_cast<size_t>(seeds[5].vertex)], 2.0, PaintMode::kAdd});
  EXPECT_EQ(seg.strokes().size(), 1u);
  ASSERT_TRUE(seg.undo_paint());
  EXPECT_TRUE(seg.strokes().empty());
  EXPECT_GT(tooth_iou(seg.labels(),
                      [&] {
                        LabelSet l;
                        l.labels = before;
                        return l;
                      }()),
            0.99);
  // Merge two teeth into one, renumber, delete.
  const int a = seeds[0].fdi, b = seeds[1].fdi;
  seg.merge_teeth(a, b);
  EXPECT_EQ(std::count(seg.labels().begin(), seg.labels().end(), b), 0);
  seg.renumber(a, 48);
  EXPECT_EQ(std::count(seg.labels().begin(), seg.labels().end(), a), 0);
  EXPECT_GT(std::count(seg.labels().begin(), seg.labels().end(), 48), 0);
  seg.delete_tooth(48);
  EXPECT_EQ(std::count(seg.labels().begin(), seg.labels().end(), 48), 0);
  // Split a tooth grown from two seeds on it into two teeth.
  seg.set_seeds(seeds);
  const int t = seeds[6].fdi;
  std::vector<int> on_t;
  for (int u = 0; u < s.mesh.num_vertices(); ++u)
    if (seg.labels()[static_cast<size_t>(u)] == t) on_t.push_back(u);
  seg.split_tooth(t, on_t.front(), on_t.back(), 18);
  EXPECT_GT(std::count(seg.labels().begin(), seg.labels().end(), 18), 0);
  EXPECT_GT(std::count(seg.labels().begin(), seg.labels().end(), t), 0);
}

// The arch frame follows the scan when it is rotated: nothing assumes a common frame.
TEST(ArchFrame, IsEquivariantUnderRotation) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  Scan s = load("t3ds-013H18FF-upper");
  ToothSegmenter seg(s.mesh);
  const ArchFrame f0 = find_arch_frame(seg.mesh(), seg.topology(), seg.curvature());
  // Occlusal from the labels: gum centroid -> teeth centroid.
  Vec3 ct = Vec3::Zero(), cg = Vec3::Zero();
  int nt = 0, ng = 0;
  for (size_t v = 0; v < s.gt.labels.size(); ++v)
    (s.gt.labels[v] ? (ct += s.mesh.positions[v], ++nt) : (cg += s.mesh.positions[v], ++ng));
  EXPECT_GT(f0.occlusal.dot((ct / nt - cg / ng).normalized()), 0.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  Mesh rot = s.mesh;
  for (auto& p : rot.positions) p = R * p + Vec3(5, -7, 3);
  ToothSegmenter seg_r(rot);
  const ArchFrame f1 = find_arch_frame(seg_r.mesh(), seg_r.topology(), seg_r.curvature());
  EXPECT_GT(f1.occlusal.dot(R * f0.occlusal), 0.99);
  EXPECT_GT(f1.anterior.dot(R * f0.anterior), 0.95);
}

TEST(AutomaticSegmentation, FindsAndNumbersTheTeethOfARealScan) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Scan s = load("iosseg-065-lower");
  ToothSegmenter seg(s.mesh);
  const AutomaticResult r = segment_automatically(seg);
  EXPECT_EQ(r.jaw, Jaw::kLower);
  LabelSet p;
  p.labels = seg.labels();
  const auto m = score_segmentation(s.gt, p);
  EXPECT_GE(m.matched, 8);  // of 12 (measured, see docs/segmentation.md)
  EXPECT_GT(m.tooth_iou, 0.75);
}

}  // namespace
}  // namespace orthoset
