#include "orthoset/io/ply.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "io_test_util.hpp"
#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/measures.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

using test::expect_format_error;

// Byte helpers to build binary PLY bodies in either byte order.
template <class T>
void put(std::string& s, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

TEST(Ply, AsciiWithQuadAndColoursInAnyOrder) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment a quad and a triangle\n"
      "element vertex 5\nproperty uchar red\nproperty float z\nproperty uchar green\nproperty double x\n"
      "property uchar blue\nproperty float y\nproperty int flags\n"
      "element face 2\nproperty uchar intensity\nproperty list uchar int vertex_indices\n"
      "end_header\n"
      "255 0 0 0 10 0 7\n"
      "0 0 255 1 20 0 7\n"
      "1 0 2 1 30 1 7\n"
      "3 0 4 0 40 1 7\n"
      "9 1 5 0.5 60 2 7\n"
      "5 4 0 1 2 3\n"
      "6 3 2 3 4\n";
  const Mesh m = read_ply(text, "quad.ply");
  ASSERT_EQ(m.num_vertices(), 5);
  ASSERT_EQ(m.num_faces(), 3);  // quad -> 2 triangles (fan), + 1 triangle
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Face{0, 2, 3}));
  EXPECT_EQ(m.faces[2], (Face{2, 3, 4}));
  EXPECT_EQ(m.positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(m.positions[4], Vec3(0.5, 2, 1));
  ASSERT_TRUE(m.has_colors());
  EXPECT_EQ(m.colors[0], (Color{255, 0, 10, 255}));
  EXPECT_EQ(m.colors[4], (Color{9, 5, 60, 255}));
  EXPECT_FALSE(m.has_normals());
}

std::string binary_tetra(bool big, bool with_normals) {
  std::string s =
      std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\nelement vertex 4\nproperty double x\nproperty short junk\nproperty float y\nproperty float z\n";
  if (with_normals) s += "property float nx\nproperty float ny\nproperty float nz\n";
  s += "element face 4\nproperty list uchar uint vertex_indices\nproperty list ushort float texcoord\n";
  s += "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& v : p) {
    put<double>(s, v[0], big);
    put<std::int16_t>(s, -3, big);
    put<float>(s, static_cast<float>(v[1]), big);
    put<float>(s, static_cast<float>(v[2]), big);
    if (with_normals) {
      put<float>(s, 0, big);
      put<float>(s, 0, big);
      put<float>(s, 1, big);
    }
  }
  const std::uint32_t f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& t : f) {
    put<std::uint8_t>(s, 3, big);
    for (auto i : t) put<std::uint32_t>(s, i, big);
    put<std::uint16_t>(s, 2, big);
    put<float>(s, 0.5f, big);
    put<float>(s, 0.25f, big);
  }
  put<std::int32_t>(s, 0, big);
  put<std::int32_t>(s, 1, big);
  return s;
}

TEST(Ply, BinaryLittleAndBigEndianGiveTheSameMesh) {
  const Mesh le = read_ply(binary_tetra(false, true), "le.ply");
  const Mesh be = read_ply(binary_tetra(true, true), "be.ply");
  test::expect_same_mesh(le, be);
  ASSERT_EQ(le.num_faces(), 4);
  EXPECT_EQ(le.faces[3], (Face{1, 2, 3}));
  EXPECT_EQ(le.positions[3], Vec3(0, 0, 1));
  ASSERT_TRUE(le.has_normals());
  EXPECT_EQ(be.normals[2], Vec3(0, 0, 1));
  EXPECT_NEAR(enclosed_volume(le), 1.0 / 6.0, 1e-12);  // closed, outward: the tetrahedron's volume
}

TEST(Ply, BinaryRoundTripKeepsPositionsColoursAndNormals) {
  Mesh m = test::icosphere(2, 10.0);
  for (int i = 0; i < m.num_vertices(); ++i) {
    m.colors.push_back(
        Color{static_cast<std::uint8_t>(i % 256), 7, static_cast<std::uint8_t>(255 - i % 256), 255});
    m.normals.push_back(m.positions[static_cast<size_t>(i)].normalized());
  }
  const Mesh back = read_ply(write_ply_binary(m), "round.ply");
  test::expect_same_mesh(m, back);  // double positions: written as double, exact
  EXPECT_EQ(back.colors, m.colors);
  for (size_t i = 0; i < m.normals.size(); ++i) EXPECT_LE((back.normals[i] - m.normals[i]).norm(), 1e-6);
}

TEST(Ply, FloatPositionsAreWrittenAsFloat) {
  Mesh m = test::box(Vec3(0, 0, 0), Vec3(1.5, 2.25, 3));  // exactly representable as float
  const std::string bytes = write_ply_binary(m);
  EXPECT_NE(bytes.find("property float x"), std::string::npos);
  test::expect_same_mesh(m, read_ply(bytes, "box.ply"));
  m.positions[0].x() = 0.1;  // not a float
  EXPECT_NE(write_ply_binary(m).find("property double x"), std::string::npos);
  test::expect_same_mesh(m, read_ply(write_ply_binary(m), "box.ply"));
}

TEST(Ply, AlphaIsWrittenOnlyWhenSomeColourIsTranslucent) {
  Mesh m = test::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  m.colors.assign(8, Color{1, 2, 3, 255});
  EXPECT_EQ(write_ply_binary(m).find("alpha"), std::string::npos);
  m.colors[5].a = 10;
  const Mesh back = read_ply(write_ply_binary(m), "a.ply");
  EXPECT_EQ(back.colors, m.colors);
}

TEST(Ply, FloatColoursAreScaledFrom01) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float r\nproperty float g\nproperty float b\nelement face 1\nproperty list uchar int "
      "vertex_index\n"
      "end_header\n0 0 0 1 0.5 0\n1 0 0 0 0 0\n0 1 0 2 -1 0\n3 0 1 2\n";
  const Mesh m = read_ply(text, "c.ply");
  EXPECT_EQ(m.colors[0], (Color{255, 128, 0, 255}));
  EXPECT_EQ(m.colors[2], (Color{255, 0, 0, 255}));  // clamped
}

TEST(Ply, ReadsASharedScanAndRoundTripsIt) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto scans = test::scans_dir();
  const Mesh m = read_mesh(scans / "t3ds-00OMSZGW-lower.ply");
  EXPECT_GT(m.num_vertices(), 8000);
  EXPECT_GE(m.num_faces(), 15999);
  const BoundingBox box = bounding_box(m);
  EXPECT_GT(box.extent().maxCoeff(), 40.0);  // mm: a full arch
  EXPECT_LT(box.extent().maxCoeff(), 120.0);
  // Binary PLY round trip through the writer is exact (float data stays float).
  const auto dir = test::temp_dir("ply_scan");
  write_mesh(m, dir / "copy.ply");
  test::expect_same_mesh(m, read_mesh(dir / "copy.ply"));
}

}  // namespace
}  // namespace orthoset
