#include "orthoset/io/obj.hpp"

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

using test::expect_format_error;

TEST(Obj, AllFaceFormsNegativeIndicesAndPolygons) {
  const char* text =
      "# a unit square as a quad and a box corner\n"
      "mtllib x.mtl\no thing\ng part\ns off\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0  # comment\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
      "usemtl m\n"
      "f 1/1/1 2/2/1 3/3/1 4/1/1\n"  // quad, v/vt/vn
      "v 0 0 1\n"
      "f -5//1 -4//1 -1//1\n"  // negative, v//vn: vertices 1, 2, 5
      "f 1/1 5/2 4/3\n"        // v/vt
      "f 2 \\\n 3 5\n"         // continued line
      "l 1 2\n";
  EXPECT_TRUE(looks_like_obj(text));
  const Mesh m = read_obj(text, "t.obj");
  ASSERT_EQ(m.num_vertices(), 5);
  ASSERT_EQ(m.num_faces(), 5);
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Face{0, 2, 3}));
  EXPECT_EQ(m.faces[2], (Face{0, 1, 4}));
  EXPECT_EQ(m.faces[3], (Face{0, 4, 3}));
  EXPECT_EQ(m.faces[4], (Face{1, 2, 4}));
  EXPECT_FALSE(m.has_colors());
}

TEST(Obj, RoundTripIsExactWithColoursAndNormals) {
  Mesh m = test::icosphere(2, 7.3, Vec3(0.1, -0.2, 0.3));
  for (int i = 0; i < m.num_vertices(); ++i) {
    m.colors.push_back(Color{static_cast<std::uint8_t>(i * 7 % 256), 0, 255, 255});
  }
  const Mesh back = read_obj(write_obj(m), "r.obj");
  test::expect_same_mesh(m, back);  // shortest round-trip decimal: exact doubles
  EXPECT_EQ(back.colors, m.colors);
  EXPECT_TRUE(manifold_report(back).is_watertight());
  m.colors.clear();
  m.normals = vertex_normals(m);
  const std::string text = write_obj(m);
  EXPECT_NE(text.find("//"), std::string::npos);
  test::expect_same_mesh(m, read_obj(text, "n.obj"));
}

}  // namespace
}  // namespace orthoset
