// The concave feature region: which holes of the band keep a wall around them after thinning.
#include "orthoset/segmentation/feature_region.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/thinning.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// Connected components of the vertices flagged `value`.
int components_of(const MeshTopology& topo, const std::vector<char>& flags, char value) {
  std::vector<char> seen(flags.size(), 0);
  int n = 0;
  for (int s = 0; s < topo.num_vertices(); ++s) {
    if (seen[static_cast<size_t>(s)] || flags[static_cast<size_t>(s)] != value) continue;
    ++n;
    std::vector<int> stack{s};
    seen[static_cast<size_t>(s)] = 1;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : topo.vertex_neighbors(v))
        if (!seen[static_cast<size_t>(w)] && flags[static_cast<size_t>(w)] == value) {
          seen[static_cast<size_t>(w)] = 1;
          stack.push_back(w);
        }
    }
  }
  return n;
}

// A concave belt round a sphere of radius 10 mm (|z| < 5 mm) with two convex patches in it: one of
// about 4.5 mm² (a cusp ringed by fissures) and one of about 50 mm² (a crown). The small one is filled,
// so the thinned band walls in the two caps and the crown only; with min_hole_area at the speck size
// (the rule off) the cusp keeps a wall loop of its own.
TEST(FeatureRegion, HolesSmallerThanACrownGetNoWall) {
  const Mesh m = test::icosphere(6, 10.0);
  const MeshTopology topo(m);
  const Vec3 cusp(10, 0, 0), crown(-10, 0, 0);
  Curvature c;
  c.k_min.assign(m.positions.size(), 0.1);
  c.k_max.assign(m.positions.size(), 0.1);
  std::vector<double> priority(m.positions.size());
  int in_cusp = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const Vec3& p = m.positions[v];
    const bool band = std::abs(p.z()) < 5 && (p - cusp).norm() > 1.2 && (p - crown).norm() > 4.0;
    c.k_min[v] = band ? -1.0 : 0.1;
    priority[v] = -std::abs(p.z());  // the equator is the band's most concave line
    in_cusp += (p - cusp).norm() <= 1.2;
  }
  ASSERT_GT(in_cusp, 3);
  auto walled = [&](double min_hole_area) {
    FeatureOptions o;
    o.min_hole_area = min_hole_area;
    std::vector<char> region = concave_feature_region(m, topo, c, o);
    thin_region(topo, priority, region);
    return components_of(topo, region, 0);  // the areas the thinned walls enclose
  };
  EXPECT_EQ(walled(FeatureOptions{}.min_hole_area), 3);  // north cap, south cap, crown
  EXPECT_EQ(walled(1.5), 4);                             // and the cusp
  FeatureOptions o;
  const std::vector<char> region = concave_feature_region(m, topo, c, o);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    if ((m.positions[v] - cusp).norm() <= 1.2) {
      EXPECT_EQ(region[v], 1) << v;
    }
    if ((m.positions[v] - crown).norm() <= 3.0) {
      EXPECT_EQ(region[v], 0) << v;
    }
  }
}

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
