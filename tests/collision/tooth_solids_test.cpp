#include "orthoset/collision/tooth_solids.hpp"

#include <gtest/gtest.h>

#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(CutByLabels, KeepsTheFacesWholeInsideOneLabelWithCompactedVertices) {
  const Mesh scan = test::icosphere(2);  // 320 faces, 162 vertices
  std::vector<int> labels(scan.positions.size(), 0);
  for (size_t i = 0; i < labels.size(); ++i) {
    const Vec3& p = scan.positions[i];
    labels[i] = p.z() > 0.3 ? 11 : (p.z() < -0.3 ? 21 : 0);
  }
  const std::map<int, Mesh> teeth = cut_by_labels(scan, labels);
  ASSERT_EQ(teeth.size(), 2u);
  for (const auto& [fdi, t] : teeth) {
    int expected = 0;
    for (const Face& f : scan.faces)
      expected += labels[static_cast<size_t>(f[0])] == fdi && labels[static_cast<size_t>(f[1])] == fdi &&
                  labels[static_cast<size_t>(f[2])] == fdi;
    EXPECT_EQ(t.num_faces(), expected) << fdi;
    EXPECT_GT(t.num_faces(), 0) << fdi;
    // Every vertex is used, and lies in its label's region.
    std::vector<int> used(t.positions.size(), 0);
    for (const Face& f : t.faces)
      for (int k : f) ++used[static_cast<size_t>(k)];
    for (size_t v = 0; v < used.size(); ++v) {
      EXPECT_GT(used[v], 0) << fdi;
      EXPECT_EQ(t.positions[v].z() > 0.3 ? 11 : 21, fdi);
    }
  }
  EXPECT_THROW(cut_by_labels(scan, std::vector<int>(3, 11)), InvalidInput);
}

}  // namespace
}  // namespace orthoset
