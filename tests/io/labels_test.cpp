#include "orthoset/io/labels.hpp"

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

using test::expect_format_error;

TEST(Labels, ValidFdiNumbers) {
  for (int q = 1; q <= 4; ++q) {
    for (int t = 1; t <= 8; ++t) EXPECT_TRUE(is_valid_fdi(10 * q + t));
  }
  for (int q = 5; q <= 8; ++q) {
    for (int t = 1; t <= 5; ++t) EXPECT_TRUE(is_valid_fdi(10 * q + t));
  }
  EXPECT_TRUE(is_valid_fdi(0));
  for (int bad : {-1, 1, 9, 10, 19, 20, 29, 49, 50, 56, 86, 90, 91, 100, 111})
    EXPECT_FALSE(is_valid_fdi(bad)) << bad;
}

TEST(Labels, ReadsTeeth3dsAndIgnoresExtraKeys) {
  const auto l = read_labels_from_memory(
      R"({"id_patient": "P1", "jaw": "lower", "labels": [0, 31, 31, 46, 0], "instances": [0, 1, 1, 2, 0],
          "source": {"repo": "x"}})",
      "a.json");
  EXPECT_EQ(l.id_patient, "P1");
  EXPECT_EQ(l.jaw, Jaw::kLower);
  EXPECT_EQ(l.labels, (std::vector<int>{0, 31, 31, 46, 0}));
  EXPECT_EQ(l.instances, (std::vector<int>{0, 1, 1, 2, 0}));
}

TEST(Labels, WriteFillsInstancesInAscendingFdiOrderAndRoundTrips) {
  ToothLabels l;
  l.id_patient = "X";
  l.jaw = Jaw::kUpper;
  l.labels = {0, 21, 11, 11, 0, 17, 21};
  const auto dir = test::temp_dir("labels_rt");
  write_labels(l, dir / "x.json");
  const auto back = read_labels(dir / "x.json");
  EXPECT_EQ(back.labels, l.labels);
  EXPECT_EQ(back.instances, (std::vector<int>{0, 3, 1, 1, 0, 2, 3}));  // 11 -> 1, 17 -> 2, 21 -> 3
  EXPECT_EQ(back.jaw, Jaw::kUpper);
  EXPECT_EQ(back.id_patient, "X");
  // Given instances are written unchanged.
  l.instances = {0, 5, 4, 4, 0, 6, 5};
  write_labels(l, dir / "x.json");
  EXPECT_EQ(read_labels(dir / "x.json").instances, l.instances);
}

TEST(Labels, BadFilesGiveFormatErrorsNamingTheFileAndTheProblem) {
  auto rd = [](const char* text) { return [text] { read_labels_from_memory(text, "bad.json"); }; };
  expect_format_error(rd("{\"labels\": [0, 11"), {"bad.json", "malformed JSON"});
  expect_format_error(rd("[1, 2]"), {"bad.json", "JSON object"});
  expect_format_error(rd("{\"jaw\": \"upper\"}"), {"bad.json", "no \"labels\""});
  expect_format_error(rd("{\"labels\": []}"), {"bad.json", "empty"});
  expect_format_error(rd("{\"labels\": [0, 11.5]}"), {"bad.json", "\"labels\"[1] is not an integer"});
  expect_format_error(rd("{\"labels\": [0, 19]}"), {"bad.json", "vertex 1 has label 19", "not an FDI"});
  expect_format_error(rd("{\"labels\": [0, 11], \"instances\": [0]}"),
                      {"bad.json", "1 instances for 2 labels"});
  expect_format_error(rd("{\"labels\": [0, 11], \"instances\": [0, 0]}"),
                      {"bad.json", "vertex 1", "instance 0"});
  expect_format_error(rd("{\"labels\": [0, 31], \"jaw\": \"upper\"}"), {"bad.json", "other jaw", "31"});
  expect_format_error(rd("{\"labels\": [0], \"jaw\": \"middle\"}"), {"bad.json", "\"jaw\""});
  expect_format_error(rd("{\"labels\": \"11\"}"), {"bad.json", "not an array"});
  // Found by the labels fuzzer: a number overflowing a double threw nlohmann's out_of_range.
  expect_format_error(rd("{\"labels\": [555555e555555555552777777777777]}"), {"bad.json", "malformed JSON"});
}

TEST(Labels, MissingFileIsAnIoError) {
  EXPECT_THROW(read_labels("/nonexistent/orthoset/x.json"), IoError);
}

TEST(Labels, CheckAgainstMesh) {
  const Mesh m = test::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  ToothLabels l;
  l.labels.assign(8, 0);
  EXPECT_NO_THROW(check_labels_match(l, m, "l.json", "m.ply"));
  l.labels.assign(7, 0);
  try {
    check_labels_match(l, m, "l.json", "m.ply");
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("l.json has 7 labels"), std::string::npos) << msg;
    EXPECT_NE(msg.find("m.ply has 8 vertices"), std::string::npos) << msg;
  }
}

TEST(Labels, SharedScansMatchTheirMeshesAndNotOthers) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto dir = test::scans_dir();
  const auto a = read_labels(dir / "t3ds-00OMSZGW-lower.json");
  const Mesh ma = read_mesh(dir / "t3ds-00OMSZGW-lower.ply");
  EXPECT_NO_THROW(check_labels_match(a, ma, "a.json", "a.ply"));
  EXPECT_EQ(a.jaw, Jaw::kLower);
  int teeth = 0;
  for (int v : a.labels) teeth += v != 0;
  EXPECT_GT(teeth, a.labels.size() / 5);  // crowns are a good part of an arch scan
  const Mesh other = read_mesh(dir / "alsh-001C-upper.ply");
  EXPECT_THROW(check_labels_match(a, other, "a.json", "other.ply"), InvalidInput);
}

}  // namespace
}  // namespace orthoset
