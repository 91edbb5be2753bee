#include "orthoset/io/stl.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "io_test_util.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

using test::expect_format_error;

const char* kAsciiTetra = R"(solid tetra
  facet normal 0 0 -1
    outer loop
      vertex 0 0 0
      vertex 0 1 0
      vertex 1 0 0
    endloop
  endfacet
  facet normal 0 -1 0
    outer loop
      vertex 0 0 0
      vertex 1 0 0
      vertex 0 0 1
    endloop
  endfacet
  facet normal -1 0 0
    outer loop
      vertex 0 0 0
      vertex 0 0 1
      vertex 0 1 0
    endloop
  endfacet
  facet normal 1 1 1
    outer loop
      vertex 1 0 0
      vertex 0 1 0
      vertex +0 0 1e0
    endloop
  endfacet
endsolid tetra
)";

TEST(Stl, AsciiIsDetectedAndWelded) {
  EXPECT_EQ(detect_stl(kAsciiTetra), MeshFormat::kStlAscii);
  const Mesh m = read_stl(kAsciiTetra, "t.stl");
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 4);
  EXPECT_NEAR(enclosed_volume(m), 1.0 / 6.0, 1e-12);
  const Mesh unwelded = read_stl(kAsciiTetra, "t.stl", ReadOptions{.weld_tolerance = -1});
  EXPECT_EQ(unwelded.num_vertices(), 12);
}

TEST(Stl, BinaryRoundTripWeldsBackToTheSameTopology) {
  const Mesh sphere = test::icosphere(3, 12.5, Vec3(1, 2, 3));
  const std::string bytes = write_stl_binary(sphere);
  EXPECT_EQ(bytes.size(), 84u + 50u * sphere.faces.size());
  EXPECT_EQ(detect_stl(bytes), MeshFormat::kStlBinary);
  const Mesh back = read_stl(bytes, "s.stl");
  EXPECT_EQ(back.num_vertices(), sphere.num_vertices());
  EXPECT_EQ(back.num_faces(), sphere.num_faces());
  // Same triangles (float precision), same orientation, closed manifold.
  for (size_t f = 0; f < sphere.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = sphere.positions[static_cast<size_t>(sphere.faces[f][static_cast<size_t>(k)])];
      const Vec3& b = back.positions[static_cast<size_t>(back.faces[f][static_cast<size_t>(k)])];
      ASSERT_LE((a - b).norm(), 1e-5);
    }
  }
  EXPECT_NEAR(enclosed_volume(back), enclosed_volume(sphere), 1e-3);
  EXPECT_TRUE(manifold_report(back).is_watertight());
}

TEST(Stl, BinaryWhoseHeaderStartsWithSolidIsStillBinary) {
  std::string bytes = write_stl_binary(test::box(Vec3(0, 0, 0), Vec3(1, 2, 3)));
  std::memcpy(bytes.data(), "solid but binary", 16);
  EXPECT_EQ(detect_stl(bytes), MeshFormat::kStlBinary);
  EXPECT_EQ(read_stl(bytes, "b.stl").num_vertices(), 8);
  // Truncated, so the size check fails: the non-text bytes still say binary, and the error says why.
  bytes.resize(bytes.size() - 10);
  EXPECT_EQ(detect_stl(bytes), MeshFormat::kStlBinary);
  expect_format_error([&] { read_stl(bytes, "b.stl"); }, {"b.stl", "12 triangles", "truncated"});
}

TEST(Stl, ToleranceWeldsNearbyCorners) {
  std::string text = kAsciiTetra;
  // Move one copy of the corner (0,0,1) by 1e-4.
  const auto at = text.find("vertex 0 0 1\n");
  text.replace(at, 12, "vertex 0 0 1.0001");
  EXPECT_EQ(read_stl(text, "t.stl").num_vertices(), 5);  // exact: the moved corner stays apart
  EXPECT_EQ(read_stl(text, "t.stl", ReadOptions{.weld_tolerance = 1e-3}).num_vertices(), 4);
}

TEST(Stl, AsciiPolygonLoopsAreTriangulated) {
  const char* quad =
      "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid q\n";
  const Mesh m = read_stl(quad, "q.stl");
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_NEAR(surface_area(m), 1.0, 1e-12);
}

}  // namespace
}  // namespace orthoset
