#include "orthoset/segmentation/seeds_from_labels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace orthoset {
namespace {

// A flat 16 x 12 mm grid (0.25 mm spacing) in two halves, x <= 0 and x >= 0, whose vertices on x = 0 are
// stored twice (a seam: each half's faces use their own copy, as in the alsh scans). Labels: a disk of
// radius 3 mm round (1, 0) is tooth 11, the rest gum.
struct SeamedGrid {
  Mesh mesh;
  std::vector<int> labels;
  explicit SeamedGrid(bool seam) {
    const int nx = 33, ny = 49;  // per half: x from -8 to 0 (or 0 to 8), y from -6 to 6
    for (int half = 0; half < 2; ++half) {
      const int base = static_cast<int>(mesh.positions.size());
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const double x = half == 0 ? -8 + 0.25 * i : 0.25 * i;
          mesh.positions.push_back({x, -6 + 0.25 * j, 0});
        }
      auto id = [&](int i, int j) {
        // Without the seam the right half's first column is the left half's last.
        if (!seam && half == 1 && i == 0) return (j * nx) + nx - 1;
        return base + j * nx + i;
      };
      for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
          mesh.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
          mesh.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    }
    for (const Vec3& p : mesh.positions) labels.push_back((p - Vec3(1, 0, 0)).norm() < 3.0 ? 11 : 0);
  }
};

// central_vertices takes the seam for an outline: its seed is the middle of the larger piece (x > 0),
// off the crown's centre; seeds_from_labels welds first and finds the centre (1, 0).
TEST(SeedsFromLabels, ASeamIsNoOutline) {
  const SeamedGrid g(true);
  const std::vector<LabelledSeed> raw = central_vertices(g.mesh, MeshTopology(g.mesh), g.labels);
  ASSERT_EQ(raw.size(), 1u);
  EXPECT_GT(g.mesh.positions[static_cast<size_t>(raw[0].vertex)].x(), 1.5);
  const std::vector<LabelledSeed> welded = seeds_from_labels(g.mesh, g.labels);
  ASSERT_EQ(welded.size(), 1u);
  EXPECT_EQ(welded[0].label, 11);
  EXPECT_LT((g.mesh.positions[static_cast<size_t>(welded[0].vertex)] - Vec3(1, 0, 0)).norm(), 0.3);
  EXPECT_EQ(g.labels[static_cast<size_t>(welded[0].vertex)], 11);
}

// Without a seam both give the same seeds.
TEST(SeedsFromLabels, EqualsCentralVerticesOnASeamlessMesh) {
  const SeamedGrid g(false);
  const std::vector<LabelledSeed> a = central_vertices(g.mesh, MeshTopology(g.mesh), g.labels);
  const std::vector<LabelledSeed> b = seeds_from_labels(g.mesh, g.labels);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].vertex, b[i].vertex);
    EXPECT_EQ(a[i].label, b[i].label);
  }
  EXPECT_LT((g.mesh.positions[static_cast<size_t>(b[0].vertex)] - Vec3(1, 0, 0)).norm(), 0.3);
}

}  // namespace
}  // namespace orthoset
