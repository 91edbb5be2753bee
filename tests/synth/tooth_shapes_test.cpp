#include "orthoset/synth/tooth_shapes.hpp"

#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// Zero crossing of f along the ray o + t d, t in [0, tmax], by bisection (f(o) < 0).
double crossing(const CrownShape& s, const Vec3& o, const Vec3& d, double tmax) {
  double lo = 0, hi = tmax;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (crown_distance(s, o + mid * d) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(ToothShapes, StandardWidthsFollowTheTable) {
  const double upper[7] = {8.5, 6.5, 7.5, 7.0, 6.5, 10.0, 9.0};
  for (int p = 1; p <= 7; ++p)
    EXPECT_DOUBLE_EQ(standard_tooth_dimensions(Jaw::kUpper, p).mesiodistal, upper[p - 1]);
  EXPECT_DOUBLE_EQ(standard_tooth_dimensions(Jaw::kLower, 1).mesiodistal, 5.0);
  EXPECT_DOUBLE_EQ(standard_tooth_dimensions(Jaw::kLower, 6).mesiodistal, 11.0);
  EXPECT_THROW(standard_tooth_dimensions(Jaw::kUpper, 9), InvalidInput);
  EXPECT_THROW(standard_tooth_dimensions(Jaw::kUnknown, 1), InvalidInput);
}

class EveryTooth : public ::testing::TestWithParam<std::tuple<Jaw, int>> {};

TEST_P(EveryTooth, CrownHasTheTableWidthDepthAndHeight) {
  const auto [jaw, pos] = GetParam();
  const ToothDimensions d = standard_tooth_dimensions(jaw, pos);
  const CrownShape s = make_crown_shape(jaw, pos);
  const Vec3 inside(0, 0, 0.4 * s.height);
  ASSERT_LT(crown_distance(s, inside), 0);
  EXPECT_GT(crown_distance(s, Vec3(0, 0, s.height + 3)), 2.0);
  EXPECT_GT(crown_distance(s, Vec3(20, 0, 5)), 10.0);
  // Mesio-distal width at the height of contour, within 0.5 mm of the table (edge rounding takes a little).
  const Vec3 contact(0, 0, s.a_max_at * s.height);
  const double md = crossing(s, contact, Vec3::UnitX(), 10) + crossing(s, contact, -Vec3::UnitX(), 10);
  EXPECT_NEAR(md, d.mesiodistal, 0.5) << "position " << pos;
  const Vec3 bl_height(0, 0, 0.3 * s.height);
  const double bl = crossing(s, bl_height, Vec3::UnitY(), 10) + crossing(s, bl_height, -Vec3::UnitY(), 10);
  EXPECT_NEAR(bl, d.buccolingual, 0.8) << "position " << pos;
  // Crown height: the highest point of the crown lies within 0.8 mm of the table height.
  double top = 0;
  for (double x = -s.a_max; x <= s.a_max; x += 0.25) {
    for (double y = -s.b_max; y <= s.b_max; y += 0.25) {
      if (crown_distance(s, Vec3(x, y, 0.5 * s.height)) < 0) {
        top = std::max(top, crossing(s, Vec3(x, y, 0.5 * s.height), Vec3::UnitZ(), 10) + 0.5 * s.height);
      }
    }
  }
  EXPECT_NEAR(top, d.crown_height, 0.8) << "position " << pos;
  // Distance-like near the surface: the gradient magnitude stays near 1.
  for (double t = -0.5; t <= 0.5; t += 0.25) {
    const Vec3 p = contact + Vec3(0.5 * md + t, 0, 0);
    const double h = 1e-4;
    const Vec3 g((crown_distance(s, p + Vec3(h, 0, 0)) - crown_distance(s, p - Vec3(h, 0, 0))) / (2 * h),
                 (crown_distance(s, p + Vec3(0, h, 0)) - crown_distance(s, p - Vec3(0, h, 0))) / (2 * h),
                 (crown_distance(s, p + Vec3(0, 0, h)) - crown_distance(s, p - Vec3(0, 0, h))) / (2 * h));
    EXPECT_GT(g.norm(), 0.6);
    EXPECT_LT(g.norm(), 1.4);
  }
  EXPECT_LT((Vec3(s.a_max, s.b_max, s.height) - Vec3(0, 0, 0.5 * s.height)).norm(), bounding_radius(s));
}

INSTANTIATE_TEST_SUITE_P(Teeth, EveryTooth,
                         ::testing::Combine(::testing::Values(Jaw::kUpper, Jaw::kLower),
                                            ::testing::Range(1, 9)));

TEST(ToothShapes, MolarsHaveCuspsAroundAFossa) {
  const CrownShape s = make_crown_shape(Jaw::kUpper, 6);
  auto surface_z = [&](double x, double y) {
    return crossing(s, Vec3(x, y, 0.3 * s.height), Vec3::UnitZ(), 10);
  };
  const double centre = surface_z(0, 0);
  for (int i = 0; i < s.num_cusps; ++i) {
    const Cusp& c = s.cusps[static_cast<size_t>(i)];
    EXPECT_GT(surface_z(c.x, c.y), centre + 0.4) << "cusp " << i;
  }
}

}  // namespace
}  // namespace orthoset
