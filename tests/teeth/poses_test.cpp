#include "orthoset/teeth/poses.hpp"

#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(Poses, ParsesTheIssueFormAndMovesPointsAboutThePivot) {
  const ToothPoses p = parse_poses(
      R"({"teeth": {"11": {"translation": [1, 0, 0], "axis": [0, 0, 2], "angle_deg": 90, "pivot": [1, 1, 0]},
                    "36": {"translation": [0, 0.5, 0]}}})",
      "p.json");
  ASSERT_EQ(p.size(), 2u);
  const Eigen::Isometry3d m = p.at(11).to_isometry(Vec3::Zero());
  // c + R(p - c) + t with c = (1,1,0), R = 90° about z, p = (2,1,0): (1,1,0) + (0,1,0) + (1,0,0).
  EXPECT_TRUE((m * Vec3(2, 1, 0)).isApprox(Vec3(2, 2, 0), 1e-12));
  EXPECT_NEAR(m.linear().determinant(), 1.0, 1e-12);
  // No pivot: the default pivot is used; pure translation.
  EXPECT_TRUE((p.at(36).to_isometry(Vec3(5, 5, 5)) * Vec3(1, 2, 3)).isApprox(Vec3(1, 2.5, 3), 1e-12));
}

TEST(Poses, DefaultPivotIsTheToothCentre) {
  ToothMotion m;
  m.axis = Vec3::UnitX();
  m.angle_deg = 30;
  const Vec3 c(3, 4, 5);
  EXPECT_TRUE((m.to_isometry(c) * c).isApprox(c, 1e-12));
}

TEST(Poses, RoundTripThroughAFile) {
  ToothPoses p;
  p[21].translation = Vec3(0.1, -0.2, 0.3);
  p[21].axis = Vec3(0, 1, 0);
  p[21].angle_deg = -7.5;
  p[21].pivot = Vec3(1, 2, 3);
  p[47].translation = Vec3(0, 0, 1);
  const auto path = test::temp_dir("poses_roundtrip") / "poses.json";
  write_poses(p, path);
  const ToothPoses q = read_poses(path);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q.at(21).translation, p[21].translation);
  EXPECT_EQ(q.at(21).angle_deg, -7.5);
  ASSERT_TRUE(q.at(21).pivot.has_value());
  EXPECT_EQ(*q.at(21).pivot, Vec3(1, 2, 3));
  EXPECT_FALSE(q.at(47).pivot.has_value());
}

void expect_format_error(const std::string& text, const std::string& part) {
  try {
    parse_poses(text, "bad.json");
    ADD_FAILURE() << "no error for " << text;
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Poses, BadInputNamesTheFileAndTheProblem) {
  expect_format_error("{", "not valid JSON");
  expect_format_error(R"({"poses": {}})", "\"teeth\"");
  expect_format_error(R"({"teeth": {"19": {}}})", "\"19\" is not an FDI tooth number");
  expect_format_error(R"({"teeth": {"11x": {}}})", "not an FDI");
  expect_format_error(R"({"teeth": {"11": {"translation": [1, 2]}}})", "three numbers");
  expect_format_error(R"({"teeth": {"11": {"angle_deg": 5}}})", "no non-zero \"axis\"");
  expect_format_error(R"({"teeth": {"11": {"axis": [0, 0, 0], "angle_deg": 5}}})", "axis");
  expect_format_error(R"({"teeth": {"11": {"shift": [0, 0, 1]}}})", "unknown key \"shift\"");
  EXPECT_THROW(read_poses("/nonexistent/poses.json"), IoError);
}

}  // namespace
}  // namespace orthoset
