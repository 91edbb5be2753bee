// `orthoset synth` end to end: files written, read back, labels matching the mesh; errors exit 3.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/topology.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

int synth(const std::string& args, std::string* out) {
  return test::run_command(test::cli_path().string() + " synth " + args, out);
}

TEST(CmdSynth, WritesMeshLabelsAndPosesThatMatch) {
  const auto dir = test::temp_dir("cmd_synth_single");
  std::string out;
  ASSERT_EQ(synth("--seed 1 --jaw lower --vertices 10000 --open --json -o " + (dir / "x.ply").string(), &out),
            0)
      << out;
  const auto summary = nlohmann::json::parse(out);
  EXPECT_EQ(summary["arches"][0]["jaw"], "lower");
  const Mesh mesh = read_mesh(dir / "x.ply");
  const ToothLabels labels = read_labels(dir / "x.json");
  EXPECT_NO_THROW(check_labels_match(labels, mesh, "x.json", "x.ply"));
  EXPECT_EQ(labels.jaw, Jaw::kLower);
  EXPECT_EQ(summary["arches"][0]["vertices"].get<int>(), mesh.num_vertices());
  EXPECT_FALSE(manifold_report(mesh).is_closed());  // --open
  std::ifstream poses_file(dir / "x.poses.json");
  const auto poses = nlohmann::json::parse(poses_file);
  const auto& teeth = poses["jaws"]["lower"]["teeth"];
  EXPECT_EQ(teeth.size(), 14u);
  for (const auto& [fdi, t] : teeth.items()) {
    const Vec3 occlusal(t["occlusal_axis"][0], t["occlusal_axis"][1], t["occlusal_axis"][2]);
    const Vec3 mesial(t["mesial_axis"][0], t["mesial_axis"][1], t["mesial_axis"][2]);
    EXPECT_NEAR(occlusal.norm(), 1.0, 1e-3) << fdi;
    EXPECT_NEAR(occlusal.dot(mesial), 0.0, 1e-3) << fdi;
    // Mesial points towards the midline (x = 0) in the arch frame.
    EXPECT_LT(mesial.x() * t["centre"][0].get<double>(), 0.0) << fdi;
  }
}

TEST(CmdSynth, PairWritesTwoArchesInOneFrame) {
  const auto dir = test::temp_dir("cmd_synth_pair");
  std::string out;
  ASSERT_EQ(
      synth("--seed 2 --jaw both --vertices 8000 --teeth 12 --missing 35 -o " + (dir / "p.ply").string(),
            &out),
      0)
      << out;
  const ToothLabels up = read_labels(dir / "p-upper.json");
  const ToothLabels lo = read_labels(dir / "p-lower.json");
  EXPECT_NO_THROW(check_labels_match(up, read_mesh(dir / "p-upper.ply"), "up", "up"));
  EXPECT_NO_THROW(check_labels_match(lo, read_mesh(dir / "p-lower.ply"), "lo", "lo"));
  EXPECT_EQ(std::count(lo.labels.begin(), lo.labels.end(), 35), 0);
  std::ifstream poses_file(dir / "p.poses.json");
  const auto poses = nlohmann::json::parse(poses_file);
  EXPECT_EQ(poses["jaws"]["upper"]["teeth"].size(), 12u);
  EXPECT_EQ(poses["jaws"]["lower"]["teeth"].size(), 11u);
  EXPECT_GT(poses["occlusion"]["overjet"].get<double>(), 0.0);
}

TEST(CmdSynth, BadOptionsExitThreeWithAMessageAndWriteNothing) {
  const auto dir = test::temp_dir("cmd_synth_bad");
  std::string out;
  EXPECT_EQ(synth("--teeth 13 -o " + (dir / "a.ply").string(), &out), 3);
  EXPECT_NE(out.find("--teeth 13"), std::string::npos) << out;
  EXPECT_EQ(synth("--vertices 5000 --missing 45 -o " + (dir / "a.ply").string(), &out), 3);
  EXPECT_NE(out.find("45"), std::string::npos) << out;
  EXPECT_EQ(synth("--arch-form horseshoe -o " + (dir / "a.ply").string(), &out), 3);
  EXPECT_EQ(synth("--rotate 11 -o " + (dir / "a.ply").string(), &out), 3);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.ply"));
}

}  // namespace
}  // namespace orthoset
