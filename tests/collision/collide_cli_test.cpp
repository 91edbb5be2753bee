// `orthoset collide A B --motion M.json [--gap] --json` end to end.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "orthoset/caseio/case.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(CollideCli, TwoCubesMeetAtTheExactTime) {
  const auto dir = test::temp_dir("collide_cli");
  write_mesh(test::box(Vec3(0, 0, 0), Vec3(1, 1, 1)), dir / "a.stl");
  write_mesh(test::box(Vec3(3, 0.2, 0.1), Vec3(4, 1.2, 1.1)), dir / "b.ply");
  std::ofstream(dir / "m.json")
      << R"({"translation": [-4, 0, 0], "axis": [0, 0, 1], "angle_deg": 0, "pivot": [0, 0, 0]})";
  std::string out;
  const std::string cmd = test::cli_path().string() + " collide " + (dir / "a.stl").string() + " " +
                          (dir / "b.ply").string() + " --motion " + (dir / "m.json").string() +
                          " --gap 0.5 --json";
  ASSERT_EQ(test::run_command(cmd + " 2>/dev/null", &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_TRUE(j.at("hit").get<bool>());
  // Gap 2 closes to 0.5 at t = 0.375; reported no later and within 1 µm / 4 mm.
  EXPECT_LE(j.at("toi").get<double>(), 0.375);
  EXPECT_GE(j.at("toi").get<double>(), 0.375 - 1e-3 / 4.0);
  EXPECT_NEAR(j.at("distance_start").get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j.at("distance_end").get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j.at("contact").at("normal")[0].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j.at("contact").at("point_a")[0].get<double>(), 1.0, 1e-9);
}

TEST(CollideCli, NoContactAndBadMotionFile) {
  const auto dir = test::temp_dir("collide_cli_bad");
  write_mesh(test::box(Vec3(0, 0, 0), Vec3(1, 1, 1)), dir / "a.obj");
  write_mesh(test::icosphere(2, 0.5, Vec3(3, 0.5, 0.5)), dir / "b.stl");
  std::ofstream(dir / "m.json")
      << R"({"translation": [0, 3, 0], "axis": [1, 0, 0], "angle_deg": 10, "pivot": [3, 0.5, 0.5]})";
  std::string out;
  const std::string base =
      test::cli_path().string() + " collide " + (dir / "a.obj").string() + " " + (dir / "b.stl").string();
  ASSERT_EQ(test::run_command(base + " --motion " + (dir / "m.json").string() + " --json 2>/dev/null", &out),
            0)
      << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_FALSE(j.at("hit").get<bool>());
  EXPECT_TRUE(j.at("contact").is_null());
  std::ofstream(dir / "bad.json") << R"({"translation": [0, "x", 0]})";
  EXPECT_EQ(test::run_command(base + " --motion " + (dir / "bad.json").string(), &out), 3);
  EXPECT_NE(out.find("bad.json"), std::string::npos) << out;
  EXPECT_NE(out.find("translation"), std::string::npos) << out;
}

}  // namespace
}  // namespace orthoset

namespace orthoset {
namespace {

// The case form on a two-tooth arch: tooth 21 (a cube 2 mm from tooth 11) moves 4 mm towards it.
TEST(CollideCli, CaseFormReportsTheFirstContactPerToothPair) {
  const auto dir = test::temp_dir("collide_cli_case");
  Mesh arch = test::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Mesh second = test::box(Vec3(3, 0.2, 0.1), Vec3(4, 1.2, 1.1));
  for (const Face& f : second.faces) arch.faces.push_back({f[0] + 8, f[1] + 8, f[2] + 8});
  arch.positions.insert(arch.positions.end(), second.positions.begin(), second.positions.end());
  ToothLabels labels;
  labels.jaw = Jaw::kUpper;
  labels.labels.assign(8, 11);
  labels.labels.resize(16, 21);
  std::ofstream(dir / "poses.json") << R"({"teeth": {"21": {"translation": [-4, 0, 0]}}})";
  Case c;
  c.name = "t";
  c.upper = ArchData{arch, labels};
  c.documents["tooth_poses"] = nlohmann::json::parse(R"({"teeth": {"21": {"translation": [-4, 0, 0]}}})");
  save_case(c, dir / "case");
  for (const std::string& to : {(dir / "poses.json").string(), std::string("tooth_poses")}) {
    std::string out;
    const std::string cmd = test::cli_path().string() + " collide " + (dir / "case").string() +
                            " --poses scan --to " + to + " --json";
    ASSERT_EQ(test::run_command(cmd + " 2>/dev/null", &out), 0) << out;
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j.at("teeth").get<int>(), 2);
    ASSERT_EQ(j.at("pairs").size(), 1u);
    const auto& p = j.at("pairs")[0];
    EXPECT_EQ(p.at("a").get<int>(), 11);
    EXPECT_EQ(p.at("b").get<int>(), 21);
    EXPECT_TRUE(p.at("hit").get<bool>());
    EXPECT_LE(p.at("toi").get<double>(), 0.5);
    EXPECT_GE(p.at("toi").get<double>(), 0.5 - 1e-3 / 4.0);
  }
  std::string out;
  EXPECT_EQ(test::run_command(test::cli_path().string() + " collide " + (dir / "case").string() +
                                  " --poses scan --to nothing",
                              &out),
            3);
  EXPECT_NE(out.find("nothing"), std::string::npos) << out;
  EXPECT_EQ(test::run_command(test::cli_path().string() + " collide " + (dir / "case").string(), &out), 2)
      << out;
  // A case file changed outside Orthoset is refused by the case loader (exit 4), naming the file.
  for (const auto& e : std::filesystem::directory_iterator(dir / "case"))
    if (e.path().filename().string().starts_with("document-tooth_poses"))
      std::ofstream(e.path(), std::ios::app) << " ";
  EXPECT_EQ(test::run_command(test::cli_path().string() + " collide " + (dir / "case").string() +
                                  " --poses scan --to tooth_poses",
                              &out),
            4)
      << out;
  EXPECT_NE(out.find("document-tooth_poses"), std::string::npos) << out;
}

}  // namespace
}  // namespace orthoset
