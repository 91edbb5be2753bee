#include "orthoset/segmentation/segmentation_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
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

// The error a malformed input gets: FormatError whose message names the file and the key. Each of these
// escaped before as a JSON library exception without the file's name, or was read as another value.
void expect_format_error(const std::function<void()>& read, const std::string& name, const std::string& key) {
  try {
    read();
    FAIL() << "no error for " << key;
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

// An integer that would wrap into the int range (a vertex, an FDI number) is an error, not another seed:
// {"vertex": 4294967297, "fdi": 4294967307} was read as vertex 1, tooth 11.
TEST(ReadSeeds, AnIntegerThatWouldWrapIsAnError) {
  expect_format_error([] { parse_seeds(R"({"seeds": [{"vertex": 4294967297}]})", "s.json", triangle()); },
                      "s.json", "vertex");
  expect_format_error(
      [] { parse_seeds(R"({"seeds": [{"vertex": 1, "fdi": 4294967307}]})", "s.json", triangle()); }, "s.json",
      "fdi");
  expect_format_error([] { parse_seeds(R"({"seeds": [{"vertex": 1, "fdi": 19}]})", "s.json", triangle()); },
                      "s.json", "fdi");
  EXPECT_EQ(parse_seeds(R"({"seeds": [{"vertex": 2, "fdi": 48}]})", "s.json", triangle()).at(0).vertex, 2);
}

// A stroke's "mode" that is not a string, and a radius that is not a positive number, name the file.
TEST(ReadStrokes, AModeThatIsNotAStringNamesTheFile) {
  expect_format_error([] { parse_strokes(R"({"strokes": [{"center": [0, 1, 2], "mode": 7}]})", "p.json"); },
                      "p.json", "mode");
  expect_format_error(
      [] { parse_strokes(R"({"strokes": [{"center": [0, 1, 2], "radius": -1}]})", "p.json"); }, "p.json",
      "radius");
  const auto strokes = parse_strokes(R"({"strokes": [{"center": [0, 1, 2], "mode": "erase"}]})", "p.json");
  ASSERT_EQ(strokes.size(), 1u);
  EXPECT_EQ(strokes[0].mode, PaintMode::kErase);
}

// A record with values of the wrong type or range names the file; a seed vertex must be >= 0 and the
// teeth FDI numbers.
TEST(SegmentationRecord, AMalformedRecordNamesTheFile) {
  expect_format_error([] { parse_segmentation_record(R"({"format": 1})", "r.json"); }, "r.json",
                      "segmentation record");
  expect_format_error(
      [] { parse_segmentation_record(R"({"format": "orthoset-segmentation", "version": "1"})", "r.json"); },
      "r.json", "version");
  expect_format_error(
      [] {
        parse_segmentation_record(R"({"format": "orthoset-segmentation", "seeds": [{"vertex": -5}]})",
                                  "r.json");
      },
      "r.json", "vertex");
  expect_format_error(
      [] { parse_segmentation_record(R"({"format": "orthoset-segmentation", "teeth": [11, 0]})", "r.json"); },
      "r.json", "teeth");
  expect_format_error(
      [] { parse_segmentation_record(R"({"format": "orthoset-segmentation", "jaw": 3})", "r.json"); },
      "r.json", "jaw");
}

}  // namespace
}  // namespace orthoset
