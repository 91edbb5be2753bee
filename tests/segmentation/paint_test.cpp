#include "orthoset/segmentation/paint.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(Paint, StrokeCoversTheBallAroundItsCentre) {
  const Mesh m = test::icosphere(3, 10.0);
  const MeshTopology topo(m);
  const PaintStroke s{Vec3(0, 0, 10), 3.0, PaintMode::kAdd};
  const auto vs = stroke_vertices(m, topo, s);
  ASSERT_FALSE(vs.empty());
  int inside = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    inside += (m.positions[static_cast<size_t>(v)] - s.center).norm() <= 3.0;
  EXPECT_EQ(static_cast<int>(vs.size()), inside);
  for (int v : vs) EXPECT_LE((m.positions[static_cast<size_t>(v)] - s.center).norm(), 3.0);
  EXPECT_TRUE(stroke_vertices(m, topo, {Vec3(0, 0, 30), 3.0, PaintMode::kAdd}).empty());  // off the surface
}

TEST(Paint, TheGridFindsTheSameStrokesAndBalls) {
  // Strokes found from the grid's cells equal those of a pass over the mesh (the nearest vertex too, the
  // smallest index of equal distances), on and off the surface, small and large, at any cell size; and every
  // vertex within a box's half-width is among the box's.
  const Mesh m = test::icosphere(4, 10.0);
  const MeshTopology topo(m);
  for (double cell : {0.0, 0.3, 2.0, 50.0}) {
    const VertexGrid grid(m.positions, cell);
    ASSERT_FALSE(grid.empty());
    int strokes = 0;
    for (int i = 0; i < 60; ++i) {
      const double t = 0.37 * i, z = -11.0 + 0.37 * i;
      const Vec3 c(10.5 * std::cos(t), 10.5 * std::sin(t), z);
      const double r = 0.2 + 0.15 * (i % 20);
      const PaintStroke s{c, r, PaintMode::kAdd};
      const auto expected = stroke_vertices(m, topo, s);
      EXPECT_EQ(stroke_vertices(m, topo, s, &grid), expected) << "stroke " << i << " cell " << cell;
      strokes += expected.empty() ? 0 : 1;
      std::vector<char> seen(m.positions.size(), 0);
      grid.for_each_in_box(c, r, [&](int v) { ++seen[static_cast<size_t>(v)]; });
      for (int v = 0; v < m.num_vertices(); ++v) {
        EXPECT_LE(seen[static_cast<size_t>(v)], 1);
        if ((m.positions[static_cast<size_t>(v)] - c).norm() <= r) {
          EXPECT_EQ(seen[static_cast<size_t>(v)], 1);
        }
      }
    }
    EXPECT_GT(strokes, 20);  // most strokes reach the surface
  }
  // A stroke at the sphere's centre: every vertex at (nearly) the same distance, the nearest one decided
  // by the smallest distance, then index, as in the pass over the mesh.
  const VertexGrid grid(m.positions);
  const PaintStroke at_centre{Vec3::Zero(), 10.5, PaintMode::kAdd};
  EXPECT_EQ(stroke_vertices(m, topo, at_centre, &grid), stroke_vertices(m, topo, at_centre));
}

TEST(Paint, UndoRedoRestoreExactly) {
  const Mesh m = test::icosphere(3, 10.0);
  const MeshTopology topo(m);
  std::vector<char> detected(m.positions.size(), 0);
  for (size_t v = 0; v < detected.size(); ++v) detected[v] = std::abs(m.positions[v].z()) < 2;
  FeaturePainter p(m, topo, detected);
  const auto a = p.paint({Vec3(0, 0, 10), 4.0, PaintMode::kAdd});
  const auto after_a = p.region();
  p.paint({Vec3(10, 0, 0), 3.0, PaintMode::kErase});
  const auto after_b = p.region();
  EXPECT_NE(after_a, after_b);
  EXPECT_EQ(p.strokes().size(), 2u);
  ASSERT_TRUE(p.undo());
  EXPECT_EQ(p.region(), after_a);
  ASSERT_TRUE(p.undo());
  EXPECT_EQ(p.region(), detected);
  EXPECT_FALSE(p.undo());
  ASSERT_TRUE(p.redo());
  EXPECT_EQ(p.region(), after_a);
  ASSERT_TRUE(p.redo());
  EXPECT_EQ(p.region(), after_b);
  EXPECT_FALSE(p.redo());
  // A new stroke clears the redo list; replaying the recorded strokes reproduces the region.
  p.undo();
  p.paint({Vec3(0, 10, 0), 2.0, PaintMode::kAdd});
  EXPECT_FALSE(p.can_redo());
  std::vector<char> replay = detected;
  apply_strokes(m, topo, p.strokes(), replay);
  EXPECT_EQ(replay, p.region());
}

}  // namespace
}  // namespace orthoset
