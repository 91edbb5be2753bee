// The jaw check's rerun (automatic_segmentation.cpp) starts from AutoSeeds::other_jaw: the seeds for the
// other jaw made from the partition the first call made for it. They must be what find_tooth_seeds returns
// with that jaw given, to the last bit (the rerun's labels are then those of a full second run).
#include <gtest/gtest.h>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/auto_seeding.hpp"
#include "orthoset/segmentation/tooth_segmenter.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(OtherJawSeeds, AreTheSeedsFoundWithTheOtherJawGiven) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  // A lower and an upper scan, and the two scans whose jaw the check overturns (docs/segmentation.md,
  // "Automatic seeding, round 12 (seg12b)").
  for (const char* name :
       {"iosseg-065-lower", "iosseg-011-upper", "iosseg-033-lower", "t3ds-01A6HAN6-upper"}) {
    SCOPED_TRACE(name);
    const ToothSegmenter seg(weld_duplicate_vertices(read_mesh(test::shared_dir() / "data" / "scans" /
                                                               (std::string(name) + ".ply")))
                                 .mesh);
    const AutoSeeds first = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature());
    ASSERT_TRUE(first.other_jaw);
    const Jaw flipped = first.jaw == Jaw::kUpper ? Jaw::kLower : Jaw::kUpper;
    const AutoSeeds given = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature(), {}, flipped);
    EXPECT_FALSE(given.other_jaw);  // a jaw given partitions for that jaw only
    const AutoSeeds other = first.other_jaw();
    EXPECT_EQ(other.jaw, flipped);
    EXPECT_EQ(other.midline, given.midline);
    EXPECT_EQ(other.mirror_axis, given.mirror_axis);
    EXPECT_EQ(other.palate_fraction, given.palate_fraction);
    EXPECT_EQ(other.occlusal_bend, given.occlusal_bend);
    EXPECT_EQ(other.jaw_score, given.jaw_score);
    EXPECT_EQ(other.upper_cost, given.upper_cost);
    EXPECT_EQ(other.front_narrow, given.front_narrow);
    EXPECT_EQ(other.piece_tops, given.piece_tops);
    EXPECT_EQ(other.pieces, given.pieces);
    ASSERT_EQ(other.teeth.size(), given.teeth.size());
    ASSERT_GE(other.teeth.size(), 8u);
    for (size_t i = 0; i < other.teeth.size(); ++i) {
      const ToothCandidate &a = other.teeth[i], &b = given.teeth[i];
      EXPECT_EQ(a.fdi, b.fdi);
      EXPECT_EQ(a.vertices, b.vertices);
      EXPECT_EQ(a.seeds, b.seeds);
      EXPECT_EQ(a.seed, b.seed);
      EXPECT_EQ(a.area, b.area);
      EXPECT_EQ(a.arch_position, b.arch_position);
      EXPECT_EQ(a.crown_centroid, b.crown_centroid);
    }
    // The other jaw's numbers are the other jaw's quadrants.
    for (const ToothCandidate& t : other.teeth) EXPECT_EQ(t.fdi / 10 <= 2, flipped == Jaw::kUpper) << t.fdi;
  }
}

}  // namespace
}  // namespace orthoset
