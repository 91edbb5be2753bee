#include "orthoset/segmentation/fdi_numbering.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace orthoset {
namespace {

// A lower arch laid out along the arch with the typical widths; +lateral is the patient's right (lower).
std::vector<ToothPlace> lower_arch(const std::vector<int>& skip_positions = {}) {
  const double w[8] = {5.4, 5.9, 6.9, 7.0, 7.1, 11.0, 10.5, 10.0};
  std::vector<ToothPlace> out;
  for (int side : {1, -1}) {
    double s = 0;
    for (int p = 0; p < 7; ++p) {
      const double c = s + w[p] / 2;
      s += w[p];
      if (std::find(skip_positions.begin(), skip_positions.end(), p + 1) != skip_positions.end() && side == 1)
        continue;
      out.push_back({side * c * 1.05, w[p] * 1.05, Vec3(side * c, 0, 0)});
    }
  }
  return out;
}

TEST(FdiNumbering, NumbersACompleteLowerArch) {
  const auto teeth = lower_arch();
  const Numbering n = number_teeth(teeth, Jaw::kLower);
  ASSERT_EQ(n.fdi.size(), 14u);
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(n.fdi[i], 41 + static_cast<int>(i));
  for (size_t i = 7; i < 14; ++i) EXPECT_EQ(n.fdi[i], 31 + static_cast<int>(i - 7));
}

TEST(FdiNumbering, MissingPremolarLeavesItsNumberFree) {
  const auto teeth = lower_arch({4});
  const Numbering n = number_teeth(teeth, Jaw::kLower);
  const std::vector<int> right(n.fdi.begin(), n.fdi.begin() + 6);
  EXPECT_EQ(right, (std::vector<int>{41, 42, 43, 45, 46, 47}));
}

TEST(FdiNumbering, UpperJawMirrorsTheQuadrants) {
  const Numbering n = number_teeth(lower_arch(), Jaw::kUpper);
  EXPECT_EQ(n.fdi[0] / 10, 2);  // +lateral is the patient's left in an upper jaw
  EXPECT_EQ(n.fdi[7] / 10, 1);
}

TEST(FdiNumbering, DetectsTheJawFromIncisorSpacing) {
  EXPECT_EQ(detect_jaw(lower_arch()), Jaw::kLower);  // centres 5.4 mm apart
  std::vector<ToothPlace> upper{{4.3, 8.6, Vec3(4.3, 0, 0)}, {-4.3, 8.6, Vec3(-4.3, 0, 0)}};
  EXPECT_EQ(detect_jaw(upper), Jaw::kUpper);
  EXPECT_EQ(detect_jaw({}), Jaw::kUnknown);
}

// One side of a synthetic arch: crowns at the jaw's mean centres (scaled) along a parabola, with some
// teeth removed (spaces open) and random heights, moved by a rigid motion: numbered from its spacing, every
// tooth gets its position back, in any frame.
TEST(FdiNumbering, NumbersASideFromItsSpacingInAnyFrameWithTeethRemoved) {
  const double upper[8] = {8.6, 6.6, 7.6, 7.0, 6.6, 10.2, 9.2, 8.6};
  const double lower[8] = {5.4, 5.9, 6.9, 7.0, 7.1, 11.0, 10.5, 10.0};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<std::vector<int>> removed = {{}, {2}, {4}, {5, 7}, {1}, {3, 8}};
  for (const Jaw jaw : {Jaw::kUpper, Jaw::kLower})
    for (const auto& gone : removed)
      for (const double scale : {0.9, 1.1}) {
        const double* w = jaw == Jaw::kUpper ? upper : lower;
        // Arc length s along y = -0.02 x², x >= 0, from the apex.
        auto at = [](double s) {
          double x = 0;
          for (double t = 0; t < s; t += 0.01) x += 0.01 / std::sqrt(1 + 0.0016 * x * x);
          return Vec3(x, -0.02 * x * x, 0);
        };
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
                .toRotationMatrix();
        const Vec3 t(40 * u(rng), 40 * u(rng), 40 * u(rng));
        std::vector<Vec3> centroids;
        std::vector<int> expected;
        double acc = 0;
        for (int p = 1; p <= 8; ++p) {
          const double c = acc + w[p - 1] / 2;
          acc += w[p - 1];
          if (std::find(gone.begin(), gone.end(), p) != gone.end()) continue;
          centroids.push_back(R * (at(scale * c) + Vec3(0, 0, 2 * u(rng))) + t);
          expected.push_back(p);
        }
        const std::vector<int> got =
            number_side_by_spacing(centroids, R * Vec3::Zero() + t, R * Vec3::UnitZ(), jaw);
        EXPECT_EQ(got, expected) << (jaw == Jaw::kUpper ? "upper" : "lower") << " scale " << scale;
      }
  EXPECT_TRUE(number_side_by_spacing({}, Vec3::Zero(), Vec3::UnitZ(), Jaw::kUpper).empty());
}

// The midline point a central incisor's width too far (the midline a tooth away, as the automatic mode
// meets it): left free, the side is numbered from 2; with the first position fixed at 1 (the tooth next
// to the midline known to be a central) every tooth gets its own number again, and with it fixed at 2 the
// side is numbered from 2 on by its spacing.
TEST(FdiNumbering, ASideWithItsFirstPositionFixedIsNumberedFromThere) {
  const double upper[8] = {8.6, 6.6, 7.6, 7.0, 6.6, 10.2, 9.2, 8.6};
  std::vector<Vec3> centroids;
  double acc = 0;
  for (int p = 1; p <= 7; ++p) {
    const double c = acc + upper[p - 1] / 2;
    acc += upper[p - 1];
    centroids.push_back(Vec3(c, -0.01 * c * c, 0.3 * (p % 2)));
  }
  const Vec3 midline(-upper[0], 0, 0);  // one central's width beyond the true midline (x = 0)
  const std::vector<int> free = number_side_by_spacing(centroids, midline, Vec3::UnitZ(), Jaw::kUpper);
  ASSERT_FALSE(free.empty());
  EXPECT_EQ(free[0], 2);
  const std::vector<int> one =
      number_side_by_spacing(centroids, midline, Vec3::UnitZ(), Jaw::kUpper, {.first_position = 1});
  EXPECT_EQ(one, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  const std::vector<int> two =
      number_side_by_spacing(centroids, midline, Vec3::UnitZ(), Jaw::kUpper, {.first_position = 2});
  ASSERT_EQ(two.size(), 7u);
  EXPECT_EQ(two[0], 2);
  EXPECT_TRUE(std::is_sorted(two.begin(), two.end()) &&
              std::adjacent_find(two.begin(), two.end()) == two.end());
}

// fit_side_by_spacing gives number_side_by_spacing's positions and the cost of the fit: a side of a lower
// arch at its mean widths fits exactly (cost 0 at scale 1); with one central incisor given to this side
// as well (its centroid a central's width across the midline) the fit costs more, so comparing the costs
// tells on which side a tooth belongs.
TEST(FdiNumbering, TheSpacingFitsCostTellsWhichSideATooth) {
  const double lower[8] = {5.4, 5.9, 6.9, 7.0, 7.1, 11.0, 10.5, 10.0};
  std::vector<Vec3> centroids;
  double acc = 0;
  for (int p = 1; p <= 7; ++p) {
    const double c = acc + lower[p - 1] / 2;
    acc += lower[p - 1];
    centroids.push_back(Vec3(c, 0, 0.2 * (p % 2)));
  }
  const SpacingNumbering fit = fit_side_by_spacing(centroids, Vec3::Zero(), Vec3::UnitZ(), Jaw::kLower);
  EXPECT_EQ(fit.positions, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(fit.positions, number_side_by_spacing(centroids, Vec3::Zero(), Vec3::UnitZ(), Jaw::kLower));
  EXPECT_NEAR(fit.cost, 0.0, 1e-9);
  std::vector<Vec3> more{Vec3(-lower[0] / 2, 0, 0)};
  more.insert(more.end(), centroids.begin(), centroids.end());
  const Vec3 shifted(-lower[0], 0, 0);  // the midline a central's width over
  const SpacingNumbering worse = fit_side_by_spacing(more, shifted, Vec3::UnitZ(), Jaw::kLower);
  ASSERT_EQ(worse.positions.size(), 8u);
  EXPECT_GT(worse.cost, fit.cost + 1.0);
  const SpacingNumbering none = fit_side_by_spacing({}, Vec3::Zero(), Vec3::UnitZ(), Jaw::kLower);
  EXPECT_TRUE(none.positions.empty());
  EXPECT_FALSE(std::isfinite(none.cost));
}

// spacing_cost is the fit's cost for given positions: equal to fit_side_by_spacing's at its positions, and
// for a numbering that skips a position where the spacing has no room, higher by about the skipped
// position's width plus the skip cost (here the lower lateral, 5.9 mm, + 2).
TEST(FdiNumbering, TheSpacingCostOfGivenPositions) {
  const double lower[8] = {5.4, 5.9, 6.9, 7.0, 7.1, 11.0, 10.5, 10.0};
  std::vector<Vec3> centroids;
  double acc = 0;
  for (int p = 1; p <= 6; ++p) {
    const double c = acc + lower[p - 1] / 2;
    acc += lower[p - 1];
    centroids.push_back(Vec3(c, 0, 0.3 * (p % 2)));
  }
  const SpacingNumbering fit = fit_side_by_spacing(centroids, Vec3::Zero(), Vec3::UnitZ(), Jaw::kLower);
  EXPECT_NEAR(spacing_cost(centroids, Vec3::Zero(), Vec3::UnitZ(), Jaw::kLower, fit.positions), fit.cost,
              1e-9);
  const double skipped =
      spacing_cost(centroids, Vec3::Zero(), Vec3::UnitZ(), Jaw::kLower, {1, 3, 4, 5, 6, 7});
  EXPECT_GT(skipped, fit.cost + 5.0);
  EXPECT_FALSE(
      std::isfinite(spacing_cost(centroids, Vec3::Zero(), Vec3::UnitZ(), Jaw::kLower, {1, 2, 2, 3, 4, 5})));
  EXPECT_FALSE(std::isfinite(spacing_cost(centroids, Vec3::Zero(), Vec3::UnitZ(), Jaw::kLower, {1, 2, 3})));
}

}  // namespace
}  // namespace orthoset
