#include "orthoset/collision/broad_phase.hpp"

#include <gtest/gtest.h>

#include "collision_fixtures.hpp"

namespace orthoset {
namespace {

// An "arch" of n synthetic teeth along a parabola, neighbours ~0.2 mm apart, each with a small
// random step motion (≤ 0.4 mm, ≤ 4°) about its own centre.
struct SyntheticArch {
  std::vector<Mesh> meshes;
  std::vector<std::unique_ptr<Bvh>> bvhs;
  std::vector<MovingBody> bodies;
};

SyntheticArch make_arch(int n, unsigned seed, double y_offset = 0.0) {
  SyntheticArch arch;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double x = -0.5 * (n - 1) * 8.3;
  for (int i = 0; i < n; ++i) {
    arch.meshes.push_back(test::synthetic_tooth(2, Vec3(4.0, 3.5, 5.0), 0.1));
    arch.bvhs.push_back(std::make_unique<Bvh>(arch.meshes.back()));
    MovingBody b;
    b.bvh = arch.bvhs.back().get();
    b.start.translation = Vec3(x, 0.004 * x * x + y_offset, 0.0);
    b.start.rotation = rotation_about(Vec3::UnitY(), 0.3 * u(rng));
    b.motion.translation = 0.4 * Vec3(u(rng), u(rng), u(rng));
    b.motion.axis = Vec3(u(rng), u(rng), u(rng)).normalized();
    b.motion.angle_deg = 4.0 * u(rng);
    b.motion.pivot = b.start.translation;
    arch.bodies.push_back(b);
    x += 8.3;
  }
  return arch;
}

TEST(BroadPhase, ArchContactsEqualEveryPairTestedOneByOne) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const SyntheticArch arch = make_arch(14, seed);
    ArchContacts out;
    const ContactQuery q{.gap = 0.05};
    arch_contacts(arch.bodies, q, out);
    EXPECT_GE(out.pairs.size(), 13u);  // neighbours at least
    EXPECT_LT(out.pairs.size(), 40u);  // far teeth culled
    int hits = 0;
    double first = 1.0;
    for (int i = 0; i < 14; ++i) {
      for (int j = i + 1; j < 14; ++j) {
        const ContactResult r =
            time_of_contact(arch.bodies[static_cast<size_t>(i)], arch.bodies[static_cast<size_t>(j)], q);
        const auto it = std::find(out.pairs.begin(), out.pairs.end(), BodyPair{i, j});
        if (it == out.pairs.end()) {
          EXPECT_FALSE(r.hit) << "culled pair " << i << "-" << j << " has a contact";
          continue;
        }
        const ContactResult& got = out.results[static_cast<size_t>(it - out.pairs.begin())];
        EXPECT_EQ(got.hit, r.hit);
        EXPECT_EQ(got.toi, r.toi);
        if (r.hit) {
          ++hits;
          first = std::min(first, r.toi);
        }
      }
    }
    EXPECT_EQ(out.num_hits, hits);
    if (hits > 0) {
      EXPECT_EQ(out.results[static_cast<size_t>(out.first)].toi, first);
    }
  }
}

TEST(BroadPhase, TwoArchesOnlyAcrossTheSplit) {
  SyntheticArch upper = make_arch(6, 4);
  SyntheticArch lower = make_arch(6, 5, -10.4);
  std::vector<MovingBody> all = upper.bodies;
  all.insert(all.end(), lower.bodies.begin(), lower.bodies.end());
  std::vector<BodyPair> pairs;
  swept_sphere_pairs(all, 0.0, pairs, 6);
  EXPECT_FALSE(pairs.empty());
  for (const BodyPair& p : pairs) {
    EXPECT_LT(p.a, 6);
    EXPECT_GE(p.b, 6);
  }
}

}  // namespace
}  // namespace orthoset
