#include "orthoset/teeth/tooth_frame.hpp"

#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

void expect_orthonormal(const ToothFrame& f) {
  EXPECT_NEAR(f.occlusal.norm(), 1.0, 1e-9);
  EXPECT_NEAR(f.mesial.norm(), 1.0, 1e-9);
  EXPECT_NEAR(f.buccal.norm(), 1.0, 1e-9);
  EXPECT_NEAR(f.occlusal.dot(f.mesial), 0.0, 1e-9);
  EXPECT_NEAR(f.occlusal.dot(f.buccal), 0.0, 1e-9);
  EXPECT_NEAR(f.mesial.dot(f.buccal), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(f.axes().determinant()), 1.0, 1e-9);
  EXPECT_EQ(f.handedness, f.axes().determinant() > 0 ? 1 : -1);
}

TEST(ToothFrame, SyntheticArchAxesHaveTheDocumentedSigns) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const ArchFrames frames = tooth_frames(a.mesh, parts);
  ASSERT_EQ(frames.teeth.size(), 6u);
  EXPECT_GT(frames.occlusal.z(), 0.99);  // gum -> crowns
  for (const ToothFrame& f : frames.teeth) {
    SCOPED_TRACE(f.fdi);
    expect_orthonormal(f);
    EXPECT_GT(f.occlusal.z(), 0.95);
    // Origin: on the crown, above its centre.
    const size_t k = static_cast<size_t>(std::find(a.fdi.begin(), a.fdi.end(), f.fdi) - a.fdi.begin());
    EXPECT_LT((f.origin - a.centres[k]).head<2>().norm(), 0.5);
    // Mesial: toward the midline x = 0 (teeth 1x lie at x < 0).
    const bool right = f.fdi / 10 == 1;
    EXPECT_GT(right ? f.mesial.x() : -f.mesial.x(), 0.7);
    // Buccal: away from the arch centre, i.e. toward +y for the incisors of this arch (open to -y).
    if (f.fdi % 10 == 1) {
      EXPECT_GT(f.buccal.y(), 0.9);
    }
    EXPECT_GT(f.buccal.dot(f.origin - frames.centre), 0.0);
  }
  // Left and right quadrants have opposite handedness.
  EXPECT_EQ(frames.teeth[0].handedness, -frames.teeth[3].handedness);
}

TEST(ToothFrame, RealScansGiveOrthonormalFramesPointingOcclusally) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : test::clean_scan_ids()) {
    SCOPED_TRACE(id);
    const test::Scan s = test::load_scan(id);
    const ArchParts parts = extract_parts(s.mesh, s.labels);
    const ArchFrames frames = tooth_frames(s.mesh, parts);
    for (size_t t = 0; t < frames.teeth.size(); ++t) {
      const ToothFrame& f = frames.teeth[t];
      SCOPED_TRACE(f.fdi);
      expect_orthonormal(f);
      EXPECT_GT(f.occlusal.dot(frames.occlusal), std::cos(M_PI / 4) - 1e-9);
      // The crown lies on the occlusal side of its margin.
      Vec3 mc = Vec3::Zero();
      for (int v : parts.teeth[t].margin) mc += s.mesh.positions[static_cast<size_t>(v)];
      mc /= static_cast<double>(parts.teeth[t].margin.size());
      EXPECT_GT((f.origin - mc).dot(f.occlusal), 0.0);
      // Mesial neighbour (if present) lies on the mesial side.
      const int s_pos = arch_position(f.fdi);
      const int mesial_pos = std::abs(s_pos) == 1 ? -s_pos : s_pos - (s_pos > 0 ? 1 : -1);
      for (const ToothFrame& g : frames.teeth) {
        if (arch_position(g.fdi) == mesial_pos) {
          EXPECT_GT((g.origin - f.origin).dot(f.mesial), 0.0);
        }
      }
    }
  }
}

}  // namespace
}  // namespace orthoset
