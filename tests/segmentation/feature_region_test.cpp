// The concave feature region on a real scan: a cusp ringed by concavity no longer walls off part of its crown
// (the synthetic case is in thinning_test.cpp, beside the other thinned bands).
#include "orthoset/segmentation/feature_region.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// A flat grid, nx x ny vertices `step` mm apart in x and y, each square cut along the same diagonal.
Mesh grid(int nx, int ny, double step) {
  Mesh m;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.positions.emplace_back(i * step, j * step, 0.0);
  auto at = [&](int i, int j) { return j * nx + i; };
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

// Collar gaps (FeatureOptions::collar_*): a one-vertex break in a band of one-vertex lines is filled where
// filling it closes off a long narrow strip (25 x 2 mm, as a gingival collar between the crowns' grooves and
// its edge on the palate), not where it closes off a compact piece (6 x 6 mm, as a cusp cut off by a
// fissure), nor where it closes nothing off (a break in a line with the same surface on both sides).
TEST(FeatureRegion, ACollarGapIsFilledAndACuspsIsNot) {
  const double h = 0.25;
  const Mesh m = grid(161, 49, h);
  const MeshTopology topo(m);
  auto at = [](int i, int j) { return j * 161 + i; };
  std::vector<char> flags(m.positions.size(), 0);
  auto rectangle = [&](int i0, int i1, int j0, int j1) {
    for (int i = i0; i <= i1; ++i)
      flags[static_cast<size_t>(at(i, j0))] = flags[static_cast<size_t>(at(i, j1))] = 1;
    for (int j = j0; j <= j1; ++j)
      flags[static_cast<size_t>(at(i0, j))] = flags[static_cast<size_t>(at(i1, j))] = 1;
  };
  rectangle(20, 120, 16, 24);   // the strip: 25 mm x 2 mm
  rectangle(128, 152, 16, 40);  // the compact piece: 6 mm x 6 mm
  for (int i = 10; i <= 100; ++i) flags[static_cast<size_t>(at(i, 44))] = 1;  // a line
  const int strip_gap = at(20, 20), cusp_gap = at(128, 28), line_gap = at(50, 44);
  for (int g : {strip_gap, cusp_gap, line_gap}) flags[static_cast<size_t>(g)] = 0;
  const std::vector<double> area = vertex_areas(m);
  std::vector<char> filled = flags;
  EXPECT_EQ(fill_collar_gaps(m, topo, filled, area, FeatureOptions{}), 1);
  EXPECT_EQ(filled[static_cast<size_t>(strip_gap)], 1);
  EXPECT_EQ(filled[static_cast<size_t>(cusp_gap)], 0);
  EXPECT_EQ(filled[static_cast<size_t>(line_gap)], 0);
  filled[static_cast<size_t>(strip_gap)] = 0;
  EXPECT_EQ(filled, flags);  // nothing else changed
  FeatureOptions off;
  off.collar_min_extent = 0;
  EXPECT_EQ(fill_collar_gaps(m, topo, filled, area, off), 0);
  EXPECT_EQ(filled, flags);
}

// On a real scan: alsh-014C-upper's canine 23 carries a convex patch of 1.6 mm² ringed by concavity. With
// holes filled only up to the speck size (1.5 mm²) it stays a hole of the band inside the crown, whose wall
// cut the crown in automatic mode (IoU 0.32 against the ground truth, when the automatic seeds still
// measured the parts' tops against the crown level at another place along the arch, which seeded the
// patch); with holes under 10 mm² filled the band has no hole inside 23. The automatic mode, seeded from
// the parts' tops measured right, no longer seeds the patch and grows one tooth over nearly all of 23 with
// either setting (the same labels; 122 of its 136 vertices; IoU 0.58, as the tooth also takes 73 gingiva
// vertices: the regain rule's doing, not a cut).
TEST(FeatureRegion, ACuspRingNoLongerCutsACrownOnARealScan) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "alsh-014C-upper";
  const Mesh mesh = read_mesh(test::scans_dir() / (id + ".ply"));
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  const WeldedMesh welded = weld_duplicate_vertices(mesh);
  std::vector<int> gt_welded(welded.mesh.positions.size(), 0);
  for (size_t v = 0; v < gt.labels.size(); ++v)
    gt_welded[static_cast<size_t>(welded.to_welded[v])] = gt.labels[v];
  // The holes of the band (components outside it) smaller than 10 mm² that lie wholly on GT 23.
  auto holes_in_23 = [&](double min_hole_area) {
    FeatureOptions o;
    o.min_hole_area = min_hole_area;
    ToothSegmenter seg(welded.mesh);
    const std::vector<char> band = concave_feature_region(seg.mesh(), seg.topology(), seg.curvature(), o);
    const std::vector<double> area = vertex_areas(seg.mesh());
    std::vector<char> seen(band.size(), 0);
    int count = 0;
    for (size_t s = 0; s < band.size(); ++s) {
      if (band[s] || seen[s]) continue;
      std::vector<int> stack{static_cast<int>(s)};
      seen[s] = 1;
      double a = 0;
      bool on_23 = true;
      while (!stack.empty()) {
        const auto v = static_cast<size_t>(stack.back());
        stack.pop_back();
        a += area[v];
        on_23 = on_23 && gt_welded[v] == 23;
        for (int w : seg.topology().vertex_neighbors(static_cast<int>(v)))
          if (!band[static_cast<size_t>(w)] && !seen[static_cast<size_t>(w)]) {
            seen[static_cast<size_t>(w)] = 1;
            stack.push_back(w);
          }
      }
      count += on_23 && a < 10.0;
    }
    return count;
  };
  EXPECT_EQ(holes_in_23(1.5), 1);
  EXPECT_EQ(holes_in_23(FeatureOptions{}.min_hole_area), 0);
  // The share of GT 23 that the tooth grown most over it holds (its number may differ: this is about the
  // outline, not the numbering).
  ToothSegmenter seg(welded.mesh);
  segment_automatically(seg);
  const std::vector<int> labels = unweld(seg.labels(), welded.to_welded);
  std::map<int, int> overlap;
  int n = 0;
  for (size_t v = 0; v < gt.labels.size(); ++v)
    if (gt.labels[v] == 23) ++n, overlap[labels[v]] += labels[v] > 0;
  int on_23 = 0;
  for (const auto& [fdi, c] : overlap) on_23 = std::max(on_23, c);
  EXPECT_GT(static_cast<double>(on_23) / n, 0.85);  // measured 122 of 136 vertices
}

}  // namespace
}  // namespace orthoset
