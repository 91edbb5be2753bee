#include "orthoset/synth/arch_form.hpp"

#include "orthoset/mesh/error.hpp"
#include "orthoset/synth/arch_distance.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

class EveryForm : public ::testing::TestWithParam<ArchForm> {};

TEST_P(EveryForm, MeetsTheIntermolarWidthAndIsArcLengthParametrised) {
  ArchCurveOptions o;
  o.form = GetParam();
  o.intermolar_width = 46;
  o.molar_arc_length = 41;
  const ArchCurve c(o);
  EXPECT_NEAR(c.point(41).x(), 23, 0.05);
  EXPECT_NEAR(c.point(-41).x(), -23, 0.05);
  EXPECT_NEAR(c.point(41).y(), c.point(-41).y(), 1e-9);
  EXPECT_NEAR(c.point(0).norm(), 0, 1e-9);
  for (double s = -50; s < 50; s += 2.5) {
    // A chord is never longer than its arc, and only a kink (Bonwill-Hawley's canine) shortens it much.
    const double chord = (c.point(s + 1) - c.point(s)).norm();
    EXPECT_LE(chord, 1.0 + 1e-6) << s;
    EXPECT_GE(chord, GetParam() == ArchForm::kBonwillHawley ? 0.95 : 0.98) << s;
    EXPECT_NEAR(c.tangent(s).norm(), 1.0, 1e-9);
    EXPECT_LE(c.point(s).y(), 1e-9);  // the midline is the most anterior point
  }
  // Buccal is outwards: anterior at the midline, lateral at the molars.
  EXPECT_NEAR(c.buccal(0).y(), 1.0, 1e-6);
  EXPECT_GT(c.buccal(41).x(), 0.5);
  EXPECT_LT(c.buccal(-41).x(), -0.5);
  EXPECT_EQ(parse_arch_form(arch_form_name(GetParam())), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Forms, EveryForm,
                         ::testing::Values(ArchForm::kBonwillHawley, ArchForm::kParabola, ArchForm::kEllipse,
                                           ArchForm::kBeta, ArchForm::kCatenary));

TEST(ArchForm, RejectsUnreachableWidthsAndUnknownNames) {
  ArchCurveOptions o;
  o.intermolar_width = 100;
  o.molar_arc_length = 30;
  EXPECT_THROW(ArchCurve{o}, InvalidInput);
  EXPECT_THROW(parse_arch_form("horseshoe"), InvalidInput);
}

TEST(ArchDistance, RecoversArcLengthAndSignedOffset) {
  ArchCurveOptions o;
  o.intermolar_width = 46;
  o.molar_arc_length = 41;
  const ArchCurve c(o);
  const ArchDistanceGrid grid(c, 15.0, 0.2);
  for (double s = -45; s <= 45; s += 5) {
    for (double d : {-8.0, -3.0, 0.0, 2.0, 9.0}) {
      const Vec2 p = c.point(s) + d * c.buccal(s);
      const ArchCoordinates ac = grid.at(p.x(), p.y());
      EXPECT_NEAR(ac.d, d, 0.05) << s << " " << d;
      EXPECT_NEAR(ac.s, s, 0.3) << s << " " << d;
    }
  }
  EXPECT_GE(grid.at(500, 500).d, 15.0);
}

}  // namespace
}  // namespace orthoset
