// Bad input for every reader: each case is a FormatError naming the file and what is wrong, with no
// crash and no allocation beyond what the file's size justifies.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>

#include "io_test_util.hpp"
#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/io/stl.hpp"
#include "test_support.hpp"

// The largest single allocation while `g_track` is set: proves readers do not trust header counts.
namespace {
std::atomic<bool> g_track{false};
std::atomic<size_t> g_largest{0};
}  // namespace

void* operator new(size_t n) {
  if (g_track.load(std::memory_order_relaxed)) {
    size_t prev = g_largest.load();
    while (n > prev && !g_largest.compare_exchange_weak(prev, n)) {
    }
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, size_t) noexcept {
  std::free(p);
}

namespace orthoset {
namespace {

using test::expect_format_error;

std::string ascii_ply_header(int vertices, int faces) {
  return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string binary_ply(int vertices_declared, std::uint32_t faces_declared, int vertices_written,
                       int faces_written) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                  std::to_string(vertices_declared) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(faces_declared) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < vertices_written; ++i) {
    const float v[3] = {static_cast<float>(i), static_cast<float>(i % 2), 0.0f};
    s.append(reinterpret_cast<const char*>(v), sizeof(v));
  }
  for (int f = 0; f < faces_written; ++f) {
    s += '\3';
    const std::int32_t idx[3] = {0, 1, 2};
    s.append(reinterpret_cast<const char*>(idx), sizeof(idx));
  }
  return s;
}

Mesh read(const std::string& bytes, const std::string& name) {
  return read_mesh_from_memory(bytes, name);
}

TEST(BadInput, TruncatedBinaryStl) {
  std::string bytes = write_stl_binary(test::icosphere(1));
  bytes.resize(bytes.size() - 7);
  expect_format_error([&] { read(bytes, "cut.stl"); }, {"cut.stl", "80 triangles", "truncated"});
  expect_format_error([&] { read(bytes.substr(0, 50), "tiny.stl"); },
                      {"tiny.stl", "shorter than the 84-byte header"});
}

TEST(BadInput, TruncatedAsciiStl) {
  const std::string text = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  expect_format_error([&] { read(text, "cut.stl"); }, {"cut.stl", "truncated", "facet at line 2"});
  const std::string no_end =
      "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\n";
  expect_format_error([&] { read(no_end, "noend.stl"); }, {"noend.stl", "no 'endsolid'"});
}

TEST(BadInput, TruncatedBinaryPly) {
  // Declares 3 vertices and 1 face; the face is cut in the middle of its indices.
  std::string bytes = binary_ply(3, 1, 3, 1);
  bytes.resize(bytes.size() - 2);
  expect_format_error([&] { read(bytes, "cut.ply"); }, {"cut.ply", "truncated", "face 0 of 1"});
  // Cut inside the vertices: the count check against the size fires first.
  const std::string short_vertices = binary_ply(3, 1, 2, 0);
  expect_format_error([&] { read(short_vertices, "v.ply"); },
                      {"v.ply", "claims 3 vertex elements", "only 24 bytes"});
}

TEST(BadInput, TruncatedAsciiPlyAndHeader) {
  const std::string text = ascii_ply_header(3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1";
  expect_format_error([&] { read(text, "cut.ply"); }, {"cut.ply", "truncated", "face 0 of 1"});
  expect_format_error([&] { read("ply\nformat ascii 1.0\nelement vertex 3\n", "h.ply"); },
                      {"h.ply", "no 'end_header'"});
  expect_format_error([&] { read(ascii_ply_header(3, 1) + "0 0 zero\n1 0 0\n0 1 0\n3 0 1 2\n", "nan.ply"); },
                      {"nan.ply", "vertex 0", "'z' is not a number", "zero"});
}

TEST(BadInput, CountsThatContradictTheFileSize) {
  // Binary STL: 1000 triangles declared, 2 present.
  std::string stl = write_stl_binary(test::box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  const std::uint32_t lie = 1000;
  std::memcpy(stl.data() + 80, &lie, 4);
  expect_format_error([&] { read(stl, "lie.stl"); },
                      {"lie.stl", "header says 1000 triangles", "50084 bytes", "684 bytes"});
  // Binary STL with more data than declared.
  const std::uint32_t fewer = 5;
  std::memcpy(stl.data() + 80, &fewer, 4);
  expect_format_error([&] { read(stl, "more.stl"); }, {"more.stl", "header says 5 triangles", "684 bytes"});
  // PLY: more faces declared than the rest of the file can hold.
  expect_format_error([&] { read(binary_ply(3, 500, 3, 1), "lie.ply"); },
                      {"lie.ply", "claims 500 face elements"});
}

TEST(BadInput, TwoBillionFacesInOneKilobyteFailBeforeAllocating) {
  std::string ply = binary_ply(3, 2000000000u, 3, 1);
  ply.resize(1024, '\0');
  std::string stl(1024, '\0');
  const std::uint32_t n = 2000000000u;
  std::memcpy(stl.data() + 80, &n, 4);
  std::string ascii = ascii_ply_header(3, 2000000000) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  g_largest = 0;
  g_track = true;
  const auto m1 =
      expect_format_error([&] { read(ply, "huge.ply"); }, {"huge.ply", "claims 2000000000 face elements"});
  const auto m2 =
      expect_format_error([&] { read(stl, "huge.stl"); }, {"huge.stl", "header says 2000000000 triangles"});
  const auto m3 =
      expect_format_error([&] { read(ascii, "huge_ascii.ply"); }, {"huge_ascii.ply", "2000000000 face"});
  g_track = false;
  EXPECT_LT(g_largest.load(), 64u * 1024u)
      << "a reader allocated " << g_largest.load() << " bytes for a 1 KB file";
}

TEST(BadInput, NonFiniteCoordinates) {
  expect_format_error([&] { read(ascii_ply_header(3, 1) + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "n.ply"); },
                      {"n.ply", "vertex 1 has a non-finite coordinate"});
  expect_format_error([&] { read("v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", "i.obj"); },
                      {"i.obj", "vertex 2 has a non-finite coordinate"});
  std::string stl = write_stl_binary(test::box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(stl.data() + 84 + 50 * 3 + 12 + 4, &nan, 4);  // triangle 3, first corner, y
  expect_format_error([&] { read(stl, "n.stl"); }, {"n.stl", "triangle 3 has a non-finite coordinate"});
}

TEST(BadInput, OutOfRangeIndices) {
  expect_format_error([&] { read(ascii_ply_header(3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "r.ply"); },
                      {"r.ply", "face 0 references vertex 3", "3 vertices"});
  expect_format_error([&] { read(ascii_ply_header(3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "neg.ply"); },
                      {"neg.ply", "face 0 references vertex -1"});
  expect_format_error([&] { read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "r.obj"); },
                      {"r.obj", "line 4", "face index 4 is out of range"});
  expect_format_error([&] { read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "neg.obj"); },
                      {"neg.obj", "line 4", "face index -4 is out of range"});
  expect_format_error([&] { read("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "zero.obj"); },
                      {"zero.obj", "bad face index '0'"});
}

TEST(BadInput, EmptyMeshes) {
  expect_format_error([&] { read(ascii_ply_header(3, 0) + "0 0 0\n1 0 0\n0 1 0\n", "e.ply"); },
                      {"e.ply", "empty", "no faces"});
  std::string stl(84, '\0');
  expect_format_error([&] { read(stl, "e.stl"); }, {"e.stl", "empty"});
  expect_format_error([&] { read("solid e\nendsolid e\n", "e2.stl"); }, {"e2.stl", "empty"});
  expect_format_error([&] { read("v 0 0 0\nv 1 0 0\n", "e.obj"); }, {"e.obj", "empty"});
  expect_format_error([&] { read("", "zero.stl"); }, {"zero.stl", "the file is empty"});
  expect_format_error([&] { read("hello world", "x.mesh"); }, {"x.mesh", "not a mesh file"});
}

TEST(BadInput, MalformedStatements) {
  expect_format_error([&] { read("v 0 0\nf 1 1 1\n", "short.obj"); },
                      {"short.obj", "line 1", "3 coordinates"});
  expect_format_error([&] { read("v 0 0 0\nv 1 0 0\nf 1 2\n", "f.obj"); },
                      {"f.obj", "line 3", "at least 3 vertices"});
  expect_format_error([&] { read(ascii_ply_header(3, 1) + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "f.ply"); },
                      {"f.ply", "face 0 has 2 vertices"});
  expect_format_error([&] { read("ply\nformat binary_middle_endian 1.0\nend_header\n", "fmt.ply"); },
                      {"fmt.ply", "unknown format"});
  expect_format_error(
      [&] { read("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", "xyz.ply"); },
      {"xyz.ply", "lacks one of the properties x, y, z"});
}

TEST(BadInput, FilesOnDiskNameTheirPath) {
  const auto dir = test::temp_dir("bad_disk");
  std::string bytes = write_stl_binary(test::icosphere(0));
  bytes.resize(500);
  write_file_atomically(dir / "broken.stl", bytes);
  expect_format_error([&] { read_mesh(dir / "broken.stl"); }, {(dir / "broken.stl").string(), "truncated"});
  write_file_atomically(dir / "broken.json", "{\"labels\": [0, 11, 99]}");
  expect_format_error([&] { read_labels(dir / "broken.json"); },
                      {(dir / "broken.json").string(), "label 99"});
}

}  // namespace
}  // namespace orthoset
