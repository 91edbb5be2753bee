#include "orthoset/segmentation/segmentation_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

Mesh triangle() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}};
  return m;
}

std::filesystem::path written(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

// A seeds file's optional "free_radius" and "free_cap" (mm) are read into the seed.
TEST(ReadSeeds, ReadsTheFreeRadiusAndTheFreeCap) {
  const auto path =
      written("orthoset-seeds-cap.json", R"({"seeds": [{"vertex": 1, "fdi": 36, "free_cap": 2.5},)"
                                         R"( {"vertex": 2, "fdi": 0, "free_radius": 1.0}]})");
  const std::vector<ToothSeed> seeds = read_seeds(path, triangle());
  ASSERT_EQ(seeds.size(), 2u);
  EXPECT_EQ(seeds[0].fdi, 36);
  EXPECT_DOUBLE_EQ(seeds[0].free_cap, 2.5);
  EXPECT_LT(seeds[0].free_radius, 0);
  EXPECT_DOUBLE_EQ(seeds[1].free_radius, 1.0);
  EXPECT_LT(seeds[1].free_cap, 0);
  std::filesystem::remove(path);
}

// A negative or non-numeric "free_cap" is a FormatError that names the file.
TEST(ReadSeeds, ANegativeFreeCapNamesTheFile) {
  const auto path = written("orthoset-seeds-bad-cap.json", R"({"seeds": [{"vertex": 1, "free_cap": -1}]})");
  try {
    read_seeds(path, triangle());
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("orthoset-seeds-bad-cap.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("free_cap"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// The record keeps every seed's free radius and free cap (the automatic mode's clicked seeds carry caps).
TEST(SegmentationRecord, KeepsTheSeedsFreeCaps) {
  SegmentationRecord rec;
  rec.seeds = {{.vertex = 0, .fdi = 11, .free_cap = 3.25}, {.vertex = 2, .fdi = 21, .free_radius = 1.5}};
  const SegmentationRecord back =
      segmentation_record_from_json(segmentation_record_json(rec, triangle()), "record.json");
  EXPECT_EQ(back.seeds, rec.seeds);
}

}  // namespace
}  // namespace orthoset
