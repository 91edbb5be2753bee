// Automatic mode on real scans: what must not depend on the scan's frame.
#include "orthoset/segmentation/automatic_segmentation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

std::vector<int> numbers_of(const Mesh& mesh, Jaw* jaw = nullptr) {
  ToothSegmenter seg(weld_duplicate_vertices(mesh).mesh);
  const AutoSeeds found = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature());
  if (jaw) *jaw = found.jaw;
  std::vector<int> fdi;
  for (const auto& t : found.teeth) fdi.push_back(t.fdi);
  std::sort(fdi.begin(), fdi.end());
  return fdi;
}

// A rotated and moved scan gets the same jaw and the same numbers; a mirrored one (x -> -x: the other
// side's anatomy) the same jaw with every quadrant swapped (1 <-> 2, 3 <-> 4).
TEST(AutomaticSegmentation, NumbersFollowRigidMotionsAndMirrorsOfARealScan) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const char* id : {"iosseg-065-upper", "t3ds-0140W3ND-lower"}) {
    const Mesh mesh = read_mesh(test::scans_dir() / (std::string(id) + ".ply"));
    Jaw j0 = Jaw::kUnknown, j1 = Jaw::kUnknown, j2 = Jaw::kUnknown;
    const std::vector<int> n0 = numbers_of(mesh, &j0);
    EXPECT_GE(n0.size(), 10u) << id;
    Mesh moved = mesh;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(-1.9, Vec3(0.5, 0.8, -0.3).normalized()).toRotationMatrix();
    for (auto& p : moved.positions) p = Vec3(R * p) + Vec3(31, -4, 17);
    EXPECT_EQ(numbers_of(moved, &j1), n0) << id;
    EXPECT_EQ(j1, j0) << id;
    Mesh mirrored = mesh;
    for (auto& p : mirrored.positions) p.x() = -p.x();
    for (auto& f : mirrored.faces) std::swap(f[1], f[2]);  // keep the faces' orientation outward
    std::vector<int> swapped;
    for (int f : n0) {
      const int q = f / 10, p = f % 10;
      swapped.push_back((q == 1 ? 2 : q == 2 ? 1 : q == 3 ? 4 : 3) * 10 + p);
    }
    std::sort(swapped.begin(), swapped.end());
    EXPECT_EQ(numbers_of(mirrored, &j2), swapped) << id;
    EXPECT_EQ(j2, j0) << id;
  }
}

}  // namespace
}  // namespace orthoset
