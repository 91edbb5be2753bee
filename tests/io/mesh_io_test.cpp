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

}  // namespace
}  // namespace orthoset
