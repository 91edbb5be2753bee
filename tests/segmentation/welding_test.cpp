// Welding of seam vertices before segmentation, and the labels carried back to each side of a seam
// (welding.hpp). docs/segmentation.md, "Margin outlines, round 17 (seg17a)", has the corpus figures.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/tooth_segmenter.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// A flat strip of n x 2 quads cut along its middle column x = 0 by a seam: the left piece's faces use
// their own copies of the seam vertices, the right piece's faces the others (as the alsh scans store a
// crown and the gum).
struct SeamedStrip {
  Mesh mesh;
  std::vector<int> left_copy, right_copy;  // input vertices of the seam, per side
};

SeamedStrip seamed_strip(int n) {
  SeamedStrip s;
  // Columns x = -2, -1, 0 (left copy), 0 (right copy), 1, 2; rows y = 0..n.
  const std::vector<double> xs{-2, -1, 0, 0, 1, 2};
  auto id = [&](int col, int row) { return col * (n + 1) + row; };
  for (double x : xs)
    for (int row = 0; row <= n; ++row) s.mesh.positions.push_back({x, static_cast<double>(row), 0});
  auto quads = [&](int c0, int c1) {
    for (int row = 0; row < n; ++row) {
      s.mesh.faces.push_back({id(c0, row), id(c1, row), id(c1, row + 1)});
      s.mesh.faces.push_back({id(c0, row), id(c1, row + 1), id(c0, row + 1)});
    }
  };
  quads(0, 1), quads(1, 2);  // left piece: columns 0-2
  quads(3, 4), quads(4, 5);  // right piece: columns 3-5
  for (int row = 0; row <= n; ++row) s.left_copy.push_back(id(2, row)), s.right_copy.push_back(id(3, row));
  return s;
}

TEST(ToWeldedByFaces, EachSideOfASeamTakesItsOwnFacesLabel) {
  const SeamedStrip s = seamed_strip(6);
  const WeldedMesh w = weld_duplicate_vertices(s.mesh);
  ASSERT_EQ(w.merged, 7);
  // On the welded mesh the crown (11) is x < 0 and the seam itself; the gum (0) is x > 0.
  std::vector<int> welded(static_cast<size_t>(w.mesh.num_vertices()), 0);
  for (int v = 0; v < w.mesh.num_vertices(); ++v)
    if (w.mesh.positions[static_cast<size_t>(v)].x() <= 0) welded[static_cast<size_t>(v)] = 11;
  const std::vector<int> plain = unweld(welded, w.to_welded);
  const std::vector<int> by_faces = unweld(welded, to_welded_by_faces(welded, w.to_welded, s.mesh));
  for (int v : s.left_copy) EXPECT_EQ(by_faces[static_cast<size_t>(v)], 11) << v;
  for (int v : s.right_copy) {
    EXPECT_EQ(plain[static_cast<size_t>(v)], 11) << v;    // one label for both copies
    EXPECT_EQ(by_faces[static_cast<size_t>(v)], 0) << v;  // the gum's faces: gum
  }
  int differ = 0;  // only seam copies change
  for (size_t v = 0; v < plain.size(); ++v) differ += plain[v] != by_faces[v];
  EXPECT_EQ(differ, static_cast<int>(s.right_copy.size()));
}

TEST(ToWeldedByFaces, DecidesACopyByItsFacesVerticesOffTheSeam) {
  const SeamedStrip s = seamed_strip(4);
  const WeldedMesh w = weld_duplicate_vertices(s.mesh);
  auto crown_to = [&](double x_max) {
    std::vector<int> welded(static_cast<size_t>(w.mesh.num_vertices()), 0);
    for (int v = 0; v < w.mesh.num_vertices(); ++v)
      if (w.mesh.positions[static_cast<size_t>(v)].x() <= x_max) welded[static_cast<size_t>(v)] = 11;
    return welded;
  };
  // The outline one row left of the seam (the seam gum): the left copy's faces reach the crown's last
  // row only, so it takes the crown; the right copy stays gum.
  const std::vector<int> one_off = crown_to(-1);
  const std::vector<int> labels = unweld(one_off, to_welded_by_faces(one_off, w.to_welded, s.mesh));
  for (int v : s.left_copy) EXPECT_EQ(labels[static_cast<size_t>(v)], 11) << v;
  for (int v : s.right_copy) EXPECT_EQ(labels[static_cast<size_t>(v)], 0) << v;
  // Two rows off, the copies' faces are gum on both sides: nothing changes.
  const std::vector<int> two_off = crown_to(-2);
  EXPECT_EQ(to_welded_by_faces(two_off, w.to_welded, s.mesh), w.to_welded);
  // A mesh without duplicates: welding merges nothing and the map is the identity.
  const Mesh sphere = test::icosphere(2, 10.0);
  const WeldedMesh ws = weld_duplicate_vertices(sphere);
  ASSERT_EQ(ws.merged, 0);
  std::vector<int> half(static_cast<size_t>(sphere.num_vertices()), 0);
  for (int v = 0; v < sphere.num_vertices(); ++v)
    if (sphere.positions[static_cast<size_t>(v)].z() > 0) half[static_cast<size_t>(v)] = 21;
  EXPECT_EQ(to_welded_by_faces(half, ws.to_welded, sphere), ws.to_welded);
}

// A real scan that stores its crown-gum seams as duplicate vertices (alsh-004C-upper: 581 duplicated
// positions, 116 of them labelled crown on one side and gum on the other), seeded mode: carried back by
// faces, the labels match the ground truth better (measured: tooth IoU 0.8426 -> 0.8955, accuracy
// 0.8778 -> 0.9012 through `orthoset segment`).
TEST(ToWeldedByFaces, RaisesTheToothIouOfARealScanWithSeams) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "alsh-004C-upper";
  const Mesh mesh = read_mesh(test::scans_dir() / (id + ".ply"));
  const ToothLabels gt = read_labels(test::scans_dir() / (id + ".json"));
  const WeldedMesh w = weld_duplicate_vertices(mesh);
  ASSERT_GT(w.merged, 500);  // the premise: a scan with seams
  std::vector<ToothSeed> seeds;
  for (const auto& c : central_vertices(mesh, MeshTopology(mesh), gt.labels))
    seeds.push_back({w.to_welded[static_cast<size_t>(c.vertex)], c.label});
  ToothSegmenter seg(w.mesh, with_centred_seeds({}));
  seg.set_seeds(seeds);
  LabelSet truth, plain, by_faces;
  truth.labels = gt.labels;
  plain.labels = unweld(seg.labels(), w.to_welded);
  by_faces.labels = unweld(seg.labels(), to_welded_by_faces(seg.labels(), w.to_welded, mesh));
  const SegmentationScore before = score_segmentation(truth, plain);
  const SegmentationScore after = score_segmentation(truth, by_faces);
  RecordProperty("tooth_iou_before", std::to_string(before.tooth_iou));
  RecordProperty("tooth_iou_after", std::to_string(after.tooth_iou));
  EXPECT_GT(after.acc, before.acc + 0.005);
  EXPECT_GT(after.tooth_iou, before.tooth_iou + 0.02);
  EXPECT_EQ(after.matched, before.matched);
}

}  // namespace
}  // namespace orthoset
