// `orthoset segment SCAN -o CASE` and `orthoset deform CASE` as a user chains them: the case folder
// gains an arch per segmentation, keeps what it had, refuses to be overwritten when broken, and the
// stage model comes out of the case.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "orthoset/caseio/case.hpp"
#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/teeth/solid_check.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

namespace fs = std::filesystem;
constexpr int kOk = 0, kBadInput = 3, kCaseError = 4;

int run(const std::string& args, std::string* out = nullptr) {
  return test::run_command(test::cli_path().string() + " " + args + " 2>&1", out);
}

// A synthetic closed pair of arches with exact labels, made once per test (CTest runs the tests of this
// program in parallel processes, so each has its own folder).
const fs::path& synthetic_pair() {
  static const fs::path dir = [] {
    const fs::path d = test::temp_dir(std::string("cmd_segment_case_synth_") +
                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::string out;
    EXPECT_EQ(run("synth --jaw both --seed 4 --vertices 12000 -o " + (d / "s.ply").string(), &out), kOk)
        << out;
    return d;
  }();
  return dir;
}

std::string seeded(const std::string& jaw) {
  const fs::path s = synthetic_pair() / ("s-" + jaw);
  return s.string() + ".ply --seeds-from-labels " + s.string() + ".json";
}

TEST(SegmentCase, EachArchIsAddedToTheCaseAndTheRestIsKept) {
  const fs::path c = test::temp_dir("cmd_segment_case_two_arches") / "case";
  std::string out;
  ASSERT_EQ(run("segment " + seeded("upper") + " -o " + c.string(), &out), kOk) << out;
  const Case first = load_case(c);
  ASSERT_TRUE(first.upper && first.upper->labels);
  EXPECT_FALSE(first.lower);
  EXPECT_EQ(first.name, "s-upper");
  const auto up_labels = first.upper->labels->labels;

  const fs::path labels_out = c.parent_path() / "lower-labels.json";
  ASSERT_EQ(
      run("segment " + seeded("lower") + " -o " + c.string() + " --labels " + labels_out.string(), &out), kOk)
      << out;
  const Case both = load_case(c);
  ASSERT_TRUE(both.upper && both.upper->labels && both.lower && both.lower->labels);
  EXPECT_EQ(both.upper->labels->labels, up_labels);  // the upper arch is kept as it was
  EXPECT_EQ(both.lower->labels->labels, read_labels(labels_out).labels);
  EXPECT_EQ(both.lower->scan.num_vertices(), read_mesh(synthetic_pair() / "s-lower.ply").num_vertices());
  // Seeded from the ground truth: every labelled tooth is a tooth of the case's arch, numbered as labelled.
  const ToothLabels truth = read_labels(synthetic_pair() / "s-lower.json");
  std::set<int> want(truth.labels.begin(), truth.labels.end()), got;
  got.insert(both.lower->labels->labels.begin(), both.lower->labels->labels.end());
  EXPECT_EQ(got, want);
  // The segmentation records: jaw, mode and one seed per tooth, on the scan's own vertex numbers.
  for (const char* jaw : {"upper", "lower"}) {
    const auto it = both.documents.find(std::string("segmentation_") + jaw);
    ASSERT_NE(it, both.documents.end()) << jaw;
    EXPECT_EQ(it->second["jaw"], jaw);
    EXPECT_EQ(it->second["mode"], "seeded");
    const Mesh& scan = std::string(jaw) == "upper" ? both.upper->scan : both.lower->scan;
    ASSERT_FALSE(it->second["seeds"].empty());
    for (const auto& s : it->second["seeds"]) {
      const int v = s["vertex"];
      ASSERT_GE(v, 0);
      ASSERT_LT(v, scan.num_vertices());
      EXPECT_NEAR(scan.positions[static_cast<size_t>(v)].x(), s["point"][0].get<double>(), 1e-9);
    }
  }
}

TEST(SegmentCase, ABrokenCaseIsNeverOverwritten) {
  const fs::path c = test::temp_dir("cmd_segment_case_broken");
  std::ofstream(c / "case.json") << R"({"format": "orthoset-case", "schema_version": 1, "arches": )";
  const std::string before = read_file_bytes(c / "case.json");
  std::string out;
  EXPECT_EQ(run("segment " + seeded("upper") + " -o " + c.string(), &out), kCaseError) << out;
  EXPECT_NE(out.find("case.json"), std::string::npos) << out;
  EXPECT_EQ(read_file_bytes(c / "case.json"), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(c), fs::directory_iterator{}), 1);  // nothing added
}

TEST(SegmentCase, AMissingScanNamesTheFile) {
  const fs::path c = test::temp_dir("cmd_segment_case_missing");
  std::string out;
  EXPECT_EQ(run("segment " + (c / "nope.ply").string() + " -o " + (c / "case").string(), &out), kBadInput);
  EXPECT_NE(out.find("nope.ply"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(c / "case"));
}

TEST(DeformCase, TheStageModelComesOutOfTheCase) {
  const fs::path dir = test::temp_dir("cmd_deform_case");
  const fs::path c = dir / "case";
  std::string out;
  ASSERT_EQ(run("segment " + seeded("upper") + " -o " + c.string(), &out), kOk) << out;
  ASSERT_EQ(run("segment " + seeded("lower") + " -o " + c.string(), &out), kOk) << out;
  const fs::path poses = dir / "poses.json";
  std::ofstream(poses)
      << R"({"teeth": {"11": {"translation": [0, 0.5, 0], "axis": [1, 0, 0], "angle_deg": 3}}})";

  // Both arches are segmented: the user must say which.
  EXPECT_EQ(
      run("deform " + c.string() + " --poses " + poses.string() + " -o " + (dir / "x.stl").string(), &out),
      kBadInput);
  EXPECT_NE(out.find("--arch"), std::string::npos) << out;
  // No poses file and no tooth_poses document.
  EXPECT_EQ(run("deform " + c.string() + " --arch upper -o " + (dir / "x.stl").string(), &out), kBadInput);
  EXPECT_NE(out.find("tooth_poses"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "x.stl"));

  const fs::path stage = dir / "stage.stl";
  ASSERT_EQ(run("deform " + c.string() + " --arch upper --poses " + poses.string() + " --method rbf -o " +
                    stage.string(),
                &out),
            kOk)
      << out;
  const Mesh model = read_mesh(stage);
  const Mesh rest = load_case(c).upper->scan;
  EXPECT_EQ(model.faces.size(), rest.faces.size());
  EXPECT_TRUE(check_solid(model).watertight()) << out;  // the synthetic arch is closed
}

}  // namespace
}  // namespace orthoset
