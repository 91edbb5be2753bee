#include "orthoset/io/file_bytes.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(FileBytes, AtomicWriteReplacesAndLeavesNoTemporaryFiles) {
  const auto dir = test::temp_dir("atomic");
  write_file_atomically(dir / "a.txt", "first");
  write_file_atomically(dir / "a.txt", "second");
  EXPECT_EQ(read_file_bytes(dir / "a.txt"), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(FileBytes, FailedWriteKeepsTheOldFile) {
  const auto dir = test::temp_dir("atomic_fail");
  const Mesh good = test::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  write_mesh(good, dir / "m.ply");
  const std::string before = read_file_bytes(dir / "m.ply");
  Mesh bad = good;
  bad.faces[0][1] = 99;  // invalid: rejected before anything is written
  EXPECT_THROW(write_mesh(bad, dir / "m.ply"), InvalidInput);
  EXPECT_EQ(read_file_bytes(dir / "m.ply"), before);
  // Writing into a folder that does not exist fails with IoError naming the path.
  try {
    write_file_atomically(dir / "missing" / "x.ply", "x");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing/x.ply"), std::string::npos) << e.what();
  }
}

TEST(FileBytes, MissingFileAndFolderAreIoErrors) {
  EXPECT_THROW(read_file_bytes("/nonexistent/orthoset.stl"), IoError);
  EXPECT_THROW(read_file_bytes(test::temp_dir("folder")), IoError);
}

}  // namespace
}  // namespace orthoset
