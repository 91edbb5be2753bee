#include "orthoset/collision/overlap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "collision_fixtures.hpp"
#include "orthoset/collision/distance.hpp"

namespace orthoset {
namespace {

// overlap() agrees with FCL's collide() (yes/no and the set of intersecting face pairs) on random
// poses; poses within 1e-9 mm of touching are ambiguous in floating point and skipped.
void compare_with_fcl(const test::MeshPair& c, int n, double deg, double shift, unsigned seed, int* hits) {
  const Bvh a(c.a), b(c.b);
  const auto fa = test::fcl_model(c.a), fb = test::fcl_model(c.b);
  const Vec3 center_b = test::mesh_center(c.b);
  std::mt19937 rng(seed);
  std::vector<FacePair> buffer(200000);
  std::vector<std::pair<int, int>> ref;
  for (int k = 0; k < n; ++k) {
    const Pose pb = test::perturbed(rng, c.pose_b, center_b, deg, shift);
    const OverlapResult yes_no = overlap(a, Pose{}, b, pb);
    const OverlapResult all = overlap(a, Pose{}, b, pb, buffer);
    const bool fcl_hit = test::fcl_collide(*fa, Pose{}, *fb, pb, &ref);
    EXPECT_EQ(yes_no.overlapping, all.overlapping);
    // The 4-lane bounds give the same answers (the 8-lane ones run above where the CPU has AVX2).
    const OverlapResult narrow = overlap(a, Pose{}, b, pb, buffer, {.lanes = NodeBoundLanes::kFour});
    EXPECT_EQ(narrow.overlapping, all.overlapping);
    EXPECT_EQ(narrow.num_pairs, all.num_pairs);
    EXPECT_FALSE(all.truncated);
    if (all.overlapping != fcl_hit) {
      const double d = distance(a, Pose{}, b, pb).distance;
      EXPECT_LT(d, 1e-9) << c.name << " pose " << k << ": overlap " << all.overlapping << " FCL " << fcl_hit;
      continue;
    }
    if (!fcl_hit) continue;
    ++*hits;
    std::set<std::pair<int, int>> ours, theirs(ref.begin(), ref.end());
    for (int i = 0; i < all.num_pairs; ++i)
      ours.emplace(buffer[static_cast<size_t>(i)].face_a, buffer[static_cast<size_t>(i)].face_b);
    EXPECT_EQ(ours.size(), static_cast<size_t>(all.num_pairs)) << "each pair reported once";
    // Pairs touching within rounding may differ; they are a tiny fraction.
    std::vector<std::pair<int, int>> diff;
    std::set_symmetric_difference(ours.begin(), ours.end(), theirs.begin(), theirs.end(),
                                  std::back_inserter(diff));
    EXPECT_LE(diff.size(), 1 + ours.size() / 200) << c.name << " pose " << k;
  }
}

TEST(Overlap, MatchesFclOnSyntheticTeeth) {
  test::MeshPair c{
      "synthetic", test::synthetic_tooth(3, Vec3(4, 5, 6)), test::synthetic_tooth(3, Vec3(5, 4, 6), 0.2), {}};
  c.pose_b.translation = Vec3(9.0, 0.0, 0.0);
  int hits = 0;
  compare_with_fcl(c, 600, 25.0, 1.5, 5, &hits);
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 550);
}

TEST(Overlap, MatchesFclOnRealToothPairs) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto upper = test::scan_teeth("iosseg-007-upper");
  ASSERT_TRUE(upper.count(16) && upper.count(17) && upper.count(11) && upper.count(21));
  for (const auto& [x, y] : {std::pair{16, 17}, std::pair{11, 21}}) {
    test::MeshPair c{std::to_string(x) + "-" + std::to_string(y), upper.at(x), upper.at(y), {}};
    int hits = 0;
    compare_with_fcl(c, 500, 6.0, 0.8, static_cast<unsigned>(x), &hits);
    EXPECT_GT(hits, 50) << c.name;
  }
}

TEST(Overlap, TruncatesToTheBufferAndStopsEarlyWithout) {
  const Bvh a(test::icosphere(3, 2.0)), b(test::icosphere(3, 2.0));
  Pose pb;
  pb.translation = Vec3(2.0, 0, 0);
  std::vector<FacePair> few(3);
  const OverlapResult r = overlap(a, Pose{}, b, pb, few);
  EXPECT_TRUE(r.overlapping);
  EXPECT_EQ(r.num_pairs, 3);
  EXPECT_TRUE(r.truncated);
  pb.translation = Vec3(4.5, 0, 0);
  EXPECT_FALSE(overlap(a, Pose{}, b, pb).overlapping);
}

}  // namespace
}  // namespace orthoset
