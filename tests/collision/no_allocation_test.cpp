// The queries run in the 1 kHz haptic loop: they must not allocate. Global operator new is replaced
// in this test program (test_collision_noalloc, its own program: see tests/CMakeLists.txt) to count
// allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "collision_fixtures.hpp"
#include "orthoset/collision/distance.hpp"
#include "orthoset/collision/overlap.hpp"
#include "orthoset/collision/penetration.hpp"
#include "orthoset/collision/time_of_contact.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC 12 with -fsanitize=address inlines these and reports free() on memory from operator new
// (-Wmismatched-new-delete); here both sides are the malloc/free pair above, so the warning is a false
// positive of replacing the global operators.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#pragma GCC diagnostic pop

namespace orthoset {
namespace {

TEST(NoAllocation, DistanceOverlapPenetrationAndTimeOfContact) {
  const Bvh a(test::synthetic_tooth(3, Vec3(4, 5, 6))), b(test::synthetic_tooth(3, Vec3(5, 4, 6), 0.2));
  std::vector<FacePair> pairs(1000);
  DistanceCache cache;
  Pose pb;
  pb.translation = Vec3(9.0, 0.3, 0.1);
  MovingBody ma{&a, {}, {}}, mb{&b, pb, {}};
  mb.motion.translation = Vec3(-2, 0, 0);
  mb.motion.angle_deg = 10.0;
  mb.motion.pivot = Vec3(9, 0, 20);
  const long before = g_allocations.load();
  double sink = 0.0;
  for (int k = 0; k < 20; ++k) {
    pb.translation.x() = 9.0 - 0.1 * k;
    sink += distance(a, Pose{}, b, pb, {.cache = &cache}).distance;
    sink += overlap(a, Pose{}, b, pb, pairs).num_pairs;
    sink += penetration(a, Pose{}, b, pb).depth;
    sink += time_of_contact(ma, mb, {.gap = 0.01 * k, .cache = &cache}).toi;
    sink += time_of_contact(ma, mb, {.gap = 0.01 * k, .method = ContactMethod::kAdvancement}).toi;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace orthoset
