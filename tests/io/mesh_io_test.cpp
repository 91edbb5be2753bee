#include "orthoset/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "io_test_util.hpp"
#include "orthoset/io/labels.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(MeshIo, EverySharedMeshAndLabelFileReads) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto scans = test::scans_dir();
  int meshes = 0, labels = 0;
  for (const auto& dir : {scans, scans.parent_path() / "unlabeled"}) {
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const auto& p = entry.path();
      if (p.extension() == ".ply") {
        SCOPED_TRACE(p.string());
        const Mesh m = read_mesh(p);
        EXPECT_GT(m.num_faces(), 1000);
        EXPECT_NO_THROW(validate(m));
        ++meshes;
        const auto json = p.parent_path() / (p.stem().string() + ".json");
        if (std::filesystem::exists(json)) {
          const ToothLabels l = read_labels(json);
          EXPECT_NO_THROW(check_labels_match(l, m, json.string(), p.string()));
          EXPECT_NE(l.jaw, Jaw::kUnknown);
          ++labels;
        }
      }
    }
  }
  EXPECT_GE(meshes, 157);
  EXPECT_GE(labels, 157);
}

TEST(MeshIo, RealScanRoundTripsThroughEveryWriter) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Mesh scan = read_mesh(test::scans_dir() / "t3ds-00OMSZGW-lower.ply");
  const auto dir = test::temp_dir("scan_formats");
  write_mesh(scan, dir / "a.obj");
  test::expect_same_mesh(scan, read_mesh(dir / "a.obj"));  // exact
  write_mesh(scan, dir / "a.ply");
  test::expect_same_mesh(scan, read_mesh(dir / "a.ply"));  // exact (float data stays float)
  write_mesh(scan, dir / "a.stl");
  EXPECT_EQ(detect_format(dir / "a.stl"), MeshFormat::kStlBinary);
  const Mesh stl = read_mesh(dir / "a.stl");  // welded back: same vertex count, same triangles
  ASSERT_EQ(stl.num_faces(), scan.num_faces());
  EXPECT_EQ(stl.num_vertices(), scan.num_vertices());
  for (size_t f = 0; f < scan.faces.size(); ++f) {
    for (size_t k = 0; k < 3; ++k) {
      ASSERT_EQ(stl.positions[static_cast<size_t>(stl.faces[f][k])],
                scan.positions[static_cast<size_t>(scan.faces[f][k])]);
    }
  }
}

TEST(MeshIo, FormatComesFromContentNotExtension) {
  const Mesh box = test::box(Vec3(0, 0, 0), Vec3(1, 2, 3));
  const auto dir = test::temp_dir("detect");
  write_mesh(box, dir / "really_ply.stl", WriteOptions{.format = MeshFormat::kPly});
  EXPECT_EQ(detect_format(dir / "really_ply.stl"), MeshFormat::kPly);
  test::expect_same_mesh(box, read_mesh(dir / "really_ply.stl"));
  write_mesh(box, dir / "really_obj.ply", WriteOptions{.format = MeshFormat::kObj});
  EXPECT_EQ(detect_format(dir / "really_obj.ply"), MeshFormat::kObj);
  write_mesh(box, dir / "really_stl.obj", WriteOptions{.format = MeshFormat::kStlBinary});
  EXPECT_EQ(detect_format(dir / "really_stl.obj"), MeshFormat::kStlBinary);
  EXPECT_EQ(read_mesh(dir / "really_stl.obj").num_vertices(), 8);
  EXPECT_THROW(write_mesh(box, dir / "x.unknown"), InvalidInput);
}

}  // namespace
}  // namespace orthoset
