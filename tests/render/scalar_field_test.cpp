#include "render/scalar_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

Mesh triangle() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 2}, {0, 1, 5}};
  m.faces = {{0, 1, 2}};
  return m;
}

TEST(ScalarField, HeightIsMeasuredAlongTheAxisFromTheLowestVertex) {
  const ScalarField f = load_scalar_field("height", triangle());
  EXPECT_EQ(f.values, (std::vector<double>{0, 2, 5}));
  EXPECT_EQ(f.title, "height (mm)");
}

TEST(ScalarField, MeanCurvatureOfASphereIsOneOverItsRadius) {
  const Mesh s = test::icosphere(4, 5.0);
  ScalarFieldOptions o;
  o.curvature_radius = 1.0;
  const ScalarField f = load_scalar_field("curvature", s, o);
  ASSERT_EQ(f.values.size(), s.positions.size());
  double mean = 0;
  for (const double v : f.values) mean += v;
  mean /= static_cast<double>(f.values.size());
  EXPECT_NEAR(mean, 0.2, 0.01);
}

TEST(ScalarField, ReadsJsonAndTextFiles) {
  const auto dir = test::temp_dir("scalar_files");
  std::ofstream(dir / "a.json") << R"({"values": [1.5, null, -2]})";
  std::ofstream(dir / "b.json") << R"([1, 2, 3])";
  std::ofstream(dir / "c.txt") << "# comment\n1e-3, 2;3\n";
  std::ofstream(dir / "bad.txt") << "1 2 x\n";
  std::ofstream(dir / "short.json") << "[1, 2]";
  const Mesh m = triangle();
  const auto a = load_scalar_field((dir / "a.json").string(), m).values;
  EXPECT_EQ(a[0], 1.5);
  EXPECT_TRUE(std::isnan(a[1]));
  EXPECT_EQ(a[2], -2);
  EXPECT_EQ(load_scalar_field((dir / "b.json").string(), m).values, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(load_scalar_field((dir / "c.txt").string(), m).values, (std::vector<double>{1e-3, 2, 3}));
  EXPECT_THROW(load_scalar_field((dir / "bad.txt").string(), m), FormatError);
  EXPECT_THROW(load_scalar_field((dir / "short.json").string(), m), InvalidInput);
  EXPECT_THROW(load_scalar_field("no-such-field", m), InvalidInput);
}

TEST(ScalarField, ReadsAPlyVertexPropertyAsciiAndBinary) {
  const auto dir = test::temp_dir("scalar_ply");
  std::ofstream(dir / "a.ply")
      << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nproperty float quality\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n"
         "0 0 0 0.5\n1 0 2 1.5\n0 1 5 -1\n3 0 1 2\n";
  ScalarFieldOptions o;
  o.mesh_path = dir / "a.ply";
  EXPECT_EQ(load_scalar_field("ply:quality", triangle(), o).values, (std::vector<double>{0.5, 1.5, -1}));
  EXPECT_THROW(load_scalar_field("ply:missing", triangle(), o), FormatError);
  {
    std::ofstream b(dir / "b.ply", std::ios::binary);
    b << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nproperty ushort label\nelement face 1\nproperty list uchar int vertex_indices\n"
         "end_header\n";
    for (int i = 0; i < 3; ++i) {
      const float xyz[3] = {0.f, 1.f, 2.f};
      const std::uint16_t label = static_cast<std::uint16_t>(10 * (i + 1));
      b.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
      b.write(reinterpret_cast<const char*>(&label), sizeof label);
    }
  }
  o.mesh_path = dir / "b.ply";
  EXPECT_EQ(load_scalar_field("ply:label", triangle(), o).values, (std::vector<double>{10, 20, 30}));
  std::filesystem::resize_file(dir / "b.ply", std::filesystem::file_size(dir / "b.ply") - 5);
  EXPECT_THROW(read_ply_vertex_property(dir / "b.ply", "label"), FormatError);
}

}  // namespace
}  // namespace orthoset
