#include "orthoset/geometry/units.hpp"

#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

Mesh arch_box(double extent) {
  return test::box(Vec3::Zero(), Vec3(extent, 0.8 * extent, 0.3 * extent));
}

TEST(Units, ArchSizesGiveTheRightUnit) {
  EXPECT_EQ(guess_units(arch_box(70.0)).unit, LengthUnit::kMillimetres);    // arch in mm
  EXPECT_EQ(guess_units(arch_box(10.0)).unit, LengthUnit::kMillimetres);    // one tooth in mm
  EXPECT_EQ(guess_units(arch_box(0.07)).unit, LengthUnit::kMetres);         // arch in m
  EXPECT_EQ(guess_units(arch_box(0.01)).unit, LengthUnit::kMetres);         // tooth in m
  EXPECT_EQ(guess_units(arch_box(70.0 / 25.4)).unit, LengthUnit::kInches);  // arch in inches
  EXPECT_EQ(guess_units(arch_box(70000.0)).unit, LengthUnit::kMicrometres);
  EXPECT_EQ(guess_units(arch_box(1e9)).unit, LengthUnit::kUnknown);
  EXPECT_EQ(guess_units(Mesh{}).unit, LengthUnit::kUnknown);
}

TEST(Units, ScaleFactorRestoresMillimetres) {
  for (double extent : {0.07, 70.0 / 25.4, 70000.0}) {
    Mesh m = arch_box(extent);
    const UnitGuess g = guess_units(m);
    EXPECT_FALSE(g.is_millimetres());
    EXPECT_NE(g.message.find("scale by"), std::string::npos) << g.message;
    scale_mesh(m, g.scale_to_mm);
    const UnitGuess after = guess_units(m);
    EXPECT_TRUE(after.is_millimetres()) << after.message;
    EXPECT_NEAR(after.largest_extent, 70.0, 1e-9);
  }
}

TEST(Units, MessageNamesTheUnit) {
  EXPECT_NE(guess_units(arch_box(0.07)).message.find("metres"), std::string::npos);
  EXPECT_NE(guess_units(arch_box(2.7)).message.find("inches"), std::string::npos);
  EXPECT_STREQ(unit_name(LengthUnit::kMillimetres), "mm");
}

TEST(Units, ScaleRejectsBadFactors) {
  Mesh m = arch_box(1.0);
  EXPECT_THROW(scale_mesh(m, 0.0), InvalidInput);
  EXPECT_THROW(scale_mesh(m, -2.0), InvalidInput);
}

}  // namespace
}  // namespace orthoset
