#include "orthoset/collision/time_of_contact.hpp"

#include <gtest/gtest.h>

#include "collision_fixtures.hpp"
#include "orthoset/collision/box_pair.hpp"

namespace orthoset {
namespace {

// The oracle: FCL's distance sampled densely along the motion, then bisected at the first sample
// within the gap. It can miss a contact shorter than its sampling step (then it is late or says no
// contact); it is never early.
struct Oracle {
  bool hit = false;
  double toi = 1.0;
  std::vector<double> t, d;  // the samples
};

Oracle oracle(const test::FclModel& fa, const MovingBody& a, const test::FclModel& fb, const MovingBody& b,
              double gap, int samples) {
  Oracle o;
  auto dist = [&](double t) {
    const Pose pa = pose_at(a.motion, a.start, t), pb = pose_at(b.motion, b.start, t);
    return test::fcl_collide(fa, pa, fb, pb) ? 0.0 : test::fcl_distance(fa, pa, fb, pb);
  };
  for (int k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) / samples;
    o.t.push_back(t);
    o.d.push_back(dist(t));
    if (o.d.back() <= gap) {
      o.hit = true;
      double lo = k == 0 ? 0.0 : o.t[o.t.size() - 2], hi = t;
      if (k == 0) hi = 0.0;
      for (int i = 0; i < 40 && hi - lo > 1e-12; ++i) {
        const double mid = 0.5 * (lo + hi);
        (dist(mid) <= gap ? hi : lo) = mid;
      }
      o.toi = hi;
      return o;
    }
  }
  return o;
}

struct Stats {
  int hits = 0, misses = 0;
};

// Asserts the contract of time_of_contact against the oracle for one motion pair.
void check_against_oracle(const test::FclModel& fa, const MovingBody& a, const test::FclModel& fb,
                          const MovingBody& b, const ContactQuery& q, const std::string& what, Stats* stats,
                          int samples = 200) {
  const ContactResult r = time_of_contact(a, b, q);
  const Oracle o = oracle(fa, a, fb, b, q.gap, samples);
  ASSERT_TRUE(r.converged) << what;
  if (o.hit) {
    EXPECT_TRUE(r.hit) << what << ": missed a contact at t = " << o.toi;
    EXPECT_LE(r.toi, o.toi + 1e-9) << what << ": later than the oracle";
  }
  if (r.hit) {
    ++stats->hits;
    const Pose pa = pose_at(a.motion, a.start, r.toi), pb = pose_at(b.motion, b.start, r.toi);
    const double d = test::fcl_collide(fa, pa, fb, pb) ? 0.0 : test::fcl_distance(fa, pa, fb, pb);
    if (!r.at_start) {
      EXPECT_GE(d, q.gap - 1e-7) << what << ": passed the gap";
      EXPECT_LE(d, q.gap + q.tolerance + 1e-7) << what << ": stopped too early";
      // The reported pair is within the band; the true minimum may be a hair smaller.
      EXPECT_GE(r.distance, d - 1e-7) << what;
      EXPECT_LE(r.distance, q.gap + q.tolerance + 1e-12) << what;
      EXPECT_NEAR((r.point_b - r.point_a).norm(), r.distance, 1e-9);
      EXPECT_NEAR(r.normal.norm(), 1.0, 1e-9);
    }
    for (size_t k = 0; k < o.t.size() && o.t[k] < r.toi; ++k)
      EXPECT_GT(o.d[k], q.gap - 1e-7)
          << what << ": the oracle saw contact at t = " << o.t[k] << " before " << r.toi;
  } else {
    ++stats->misses;
    EXPECT_FALSE(o.hit);
    for (double d : o.d) EXPECT_GT(d, q.gap) << what;
  }
}

RigidMotion random_motion(std::mt19937& rng, const Vec3& toward, double max_shift, double max_deg,
                          double pivot_spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  RigidMotion m;
  m.translation = toward * (max_shift * u01(rng)) + Vec3(u(rng), u(rng), u(rng)) * 0.3 * max_shift;
  m.axis = Vec3(u(rng), u(rng), u(rng)).normalized();
  m.angle_deg = max_deg * u(rng);
  m.pivot = Vec3(u(rng), u(rng), u(rng)) * pivot_spread;
  return m;
}

void random_motions(const test::MeshPair& c, int n, unsigned seed, double max_shift, double max_deg,
                    double pivot_spread, double gap, Stats* stats) {
  const Bvh a(c.a), b(c.b);
  const auto fa = test::fcl_model(c.a), fb = test::fcl_model(c.b);
  std::mt19937 rng(seed);
  const Vec3 toward = (test::mesh_center(c.a) - c.pose_b.apply(test::mesh_center(c.b))).normalized();
  for (int k = 0; k < n; ++k) {
    MovingBody ma{&a, {}, random_motion(rng, -toward, 0.2 * max_shift, 0.2 * max_deg, pivot_spread)};
    MovingBody mb{&b, c.pose_b, random_motion(rng, toward, max_shift, max_deg, pivot_spread)};
    ma.motion.pivot += test::mesh_center(c.a);
    mb.motion.pivot += c.pose_b.apply(test::mesh_center(c.b));
    // Both search methods, alternately, on the same kind of motions, and every other pair of motions
    // with the 4-lane SSE node bounds instead of the 8-lane AVX2 ones (where the CPU has AVX2).
    const ContactMethod method = k % 2 ? ContactMethod::kAdvancement : ContactMethod::kEventQueue;
    const bool narrow = k % 4 >= 2;
    check_against_oracle(
        *fa, ma, *fb, mb,
        {.gap = gap, .method = method, .lanes = narrow ? NodeBoundLanes::kFour : NodeBoundLanes::kWidest},
        c.name + " motion " + std::to_string(k) + (k % 2 ? " (advancement" : " (events") +
            (narrow ? ", 4 lanes)" : ")"),
        stats);
  }
}

TEST(TimeOfContact, NeverMissesNeverLateOnRandomMotionsOfSyntheticTeeth) {
  test::MeshPair c{
      "synthetic", test::synthetic_tooth(3, Vec3(4, 5, 6)), test::synthetic_tooth(3, Vec3(5, 4, 6), 0.2), {}};
  c.pose_b.translation = Vec3(10.5, 0.0, 0.0);
  Stats s;
  random_motions(c, 80, 21, 3.0, 25.0, 8.0, 0.0, &s);
  random_motions(c, 40, 22, 3.0, 25.0, 8.0, 0.3, &s);
  EXPECT_GT(s.hits, 30);
  EXPECT_GT(s.misses, 30);
}

TEST(TimeOfContact, NeverMissesNeverLateOnRealToothPairs) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto upper = test::scan_teeth("iosseg-007-upper");
  ASSERT_TRUE(upper.count(16) && upper.count(17) && upper.count(11) && upper.count(21));
  Stats s;
  for (const auto& [x, y] : {std::pair{16, 17}, std::pair{11, 21}}) {
    test::MeshPair c{std::to_string(x) + "-" + std::to_string(y), upper.at(x), upper.at(y), {}};
    // B starts slightly pulled away from A, so that most motions start separated.
    const Vec3 away = (test::mesh_center(c.b) - test::mesh_center(c.a)).normalized();
    c.pose_b.translation = 0.6 * away;
    random_motions(c, 60, static_cast<unsigned>(x), 1.5, 8.0, 5.0, 0.0, &s);
    random_motions(c, 30, static_cast<unsigned>(y), 1.5, 8.0, 5.0, 0.2, &s);
  }
  EXPECT_GT(s.hits, 20);
  EXPECT_GT(s.misses, 10);
}

TEST(TimeOfContact, RotationAboutADistantPivot) {
  // A small angle about a pivot 60 mm away sweeps B over ~6 mm: the rotation must be accounted for.
  const Mesh ma = test::synthetic_tooth(3, Vec3(4, 5, 6)), mb = test::synthetic_tooth(3, Vec3(4, 5, 6), 0.2);
  const Bvh a(ma), b(mb);
  const auto fa = test::fcl_model(ma), fb = test::fcl_model(mb);
  Stats s;
  for (double angle : {-8.0, -5.0, 3.0, 6.0, 9.0}) {
    MovingBody body_a{&a, {}, {}};
    MovingBody body_b{&b, {}, {}};
    body_b.start.translation = Vec3(0.0, 0.0, 0.0);
    body_b.start.translation = Vec3(0.0, 12.0, 0.0);  // beside A along y
    body_b.motion.pivot = Vec3(60.0, 12.0, 0.0);
    body_b.motion.axis = Vec3::UnitZ();
    body_b.motion.angle_deg = angle;  // swings B along ∓y towards/away from A
    check_against_oracle(*fa, body_a, *fb, body_b, {}, "pivot angle " + std::to_string(angle), &s, 400);
  }
  EXPECT_GE(s.hits, 2);
  EXPECT_GE(s.misses, 1);
}

TEST(TimeOfContact, GrazingPassesAndThinIncisalEdges) {
  const Mesh sphere = test::icosphere(3, 2.0);
  const Bvh a(sphere), b(sphere);
  const auto fs = test::fcl_model(sphere);
  Stats s;
  // B passes A sideways with a clearance of ±10-30 µm around touching (sphere tessellation makes the
  // exact clearance the oracle's to decide).
  for (double offset : {3.97, 3.99, 4.0, 4.01}) {
    MovingBody ma{&a, {}, {}};
    MovingBody mb{&b, {}, {}};
    mb.start.translation = Vec3(-10.0, offset, 0.0);
    mb.motion.translation = Vec3(20.0, 0.0, 0.0);
    check_against_oracle(*fs, ma, *fs, mb, {}, "graze " + std::to_string(offset), &s, 1000);
  }
  // Two thin blades (0.4 mm) crossing edge-on at high speed: discrete checks at a few times tunnel.
  const Mesh blade = test::synthetic_tooth(2, Vec3(0.2, 4.0, 5.0), 0.05);
  const Bvh bl(blade);
  const auto fbl = test::fcl_model(blade);
  for (double z : {-4.0, 0.0, 9.5, 10.5}) {
    MovingBody ma{&bl, {}, {}};
    MovingBody mb{&bl, {}, {}};
    mb.start.rotation = rotation_about(Vec3::UnitZ(), M_PI / 2);
    mb.start.translation = Vec3(-20.0, 0.0, z);
    mb.motion.translation = Vec3(40.0, 0.0, 0.0);
    mb.motion.angle_deg = 30.0;
    mb.motion.axis = Vec3::UnitX();
    mb.motion.pivot = Vec3(0.0, 0.0, z);
    check_against_oracle(*fbl, ma, *fbl, mb, {}, "blade z " + std::to_string(z), &s, 800);
  }
  EXPECT_GE(s.hits, 4);
}

TEST(TimeOfContact, ContactAtStartAndOverlapAtStart) {
  const Mesh cube = test::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Bvh a(cube), b(cube);
  MovingBody ma{&a, {}, {}};
  MovingBody mb{&b, {}, {}};
  mb.start.translation = Vec3(1.0, 0.2, 0.0);  // face to face, touching
  mb.motion.translation = Vec3(-0.5, 0, 0);
  ContactResult r = time_of_contact(ma, mb);
  EXPECT_TRUE(r.hit);
  EXPECT_TRUE(r.at_start);
  EXPECT_EQ(r.toi, 0.0);
  mb.start.translation = Vec3(0.5, 0.2, 0.0);  // overlapping
  mb.motion.translation = Vec3(3.0, 0, 0);     // even when moving apart
  r = time_of_contact(ma, mb);
  EXPECT_TRUE(r.hit);
  EXPECT_TRUE(r.at_start);
  EXPECT_EQ(r.toi, 0.0);
  // Within the gap at the start.
  mb.start.translation = Vec3(1.1, 0.2, 0.0);
  r = time_of_contact(ma, mb, {.gap = 0.2});
  EXPECT_TRUE(r.at_start);
  EXPECT_NEAR(r.distance, 0.1, 1e-12);
}

TEST(TimeOfContact, TranslatingCubesMatchTheExactTime) {
  const Mesh cube = test::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Bvh a(cube), b(cube);
  MovingBody ma{&a, {}, {}};
  MovingBody mb{&b, {}, {}};
  mb.start.translation = Vec3(3.0, 0.3, 0.1);
  mb.motion.translation = Vec3(-4.0, 0, 0);  // gap 2 closes at t = 0.5
  ma.motion.translation = Vec3(1.0, 0, 0);   // A moving too: closing speed 5, contact at t = 0.4
  for (double gap : {0.0, 0.5}) {
    const ContactResult r = time_of_contact(ma, mb, {.gap = gap, .tolerance = 1e-4});
    ASSERT_TRUE(r.hit);
    const double exact = (2.0 - gap) / 5.0;
    EXPECT_LE(r.toi, exact + 1e-12);
    EXPECT_GE(r.toi, exact - 1e-4 / 5.0 - 1e-12);
    EXPECT_NEAR(r.normal.x(), 1.0, 1e-9);
    EXPECT_GE(r.distance, gap - 1e-12);
    EXPECT_LE(r.distance, gap + 1e-4);
  }
  mb.motion.translation = Vec3(0, 4.0, 0);  // sliding away: no contact
  EXPECT_FALSE(time_of_contact(ma, mb).hit);
}

TEST(TimeOfContact, GivingUpStaysConservativeAndMethodsAgree) {
  const Mesh ma = test::synthetic_tooth(4, Vec3(4, 5, 6)), mb = test::synthetic_tooth(4, Vec3(5, 4, 6), 0.2);
  const Bvh a(ma), b(mb);
  MovingBody body_a{&a, {}, {}};
  MovingBody body_b{&b, {}, {}};
  body_b.start.translation = Vec3(10.5, 0.3, 0.0);
  body_b.motion.translation = Vec3(-3.0, 0.2, 0.1);
  body_b.motion.axis = Vec3(0.2, 0.3, 1.0).normalized();
  body_b.motion.angle_deg = 6.0;
  body_b.motion.pivot = Vec3(10.0, 5.0, 0.0);
  const ContactResult events = time_of_contact(body_a, body_b);
  const ContactResult steps = time_of_contact(body_a, body_b, {.method = ContactMethod::kAdvancement});
  ASSERT_TRUE(events.hit && steps.hit && events.converged && steps.converged);
  // Both stop within the tolerance band before the contact: their times differ by at most the time the
  // pair needs to close 1 µm at its approach speed (well below 1e-3 here).
  EXPECT_NEAR(events.toi, steps.toi, 1e-3);
  EXPECT_LE(events.distance, 1e-3 + 1e-12);
  EXPECT_LE(steps.distance, 1e-3 + 1e-12);
  // Out of budget: still a time before the contact, flagged as not converged.
  for (ContactMethod m : {ContactMethod::kEventQueue, ContactMethod::kAdvancement}) {
    const ContactResult r = time_of_contact(body_a, body_b, {.max_iterations = 1, .method = m});
    EXPECT_TRUE(r.hit);
    EXPECT_FALSE(r.converged);
    EXPECT_LE(r.toi, std::min(events.toi, steps.toi) + 1e-12);
    EXPECT_GT(r.distance, 0.0);
  }
}

}  // namespace
}  // namespace orthoset
