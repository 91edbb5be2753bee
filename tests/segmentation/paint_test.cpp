#include "orthoset/segmentation/paint.hpp"

#include <gtest/gtest.h>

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
