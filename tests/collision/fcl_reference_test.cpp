// The FCL reference of the collision tests (declared in collision_fixtures.hpp), forwarded to the FCL
// adapter the benchmark uses too (bench/peers/fcl_adapter.hpp). No test here: the name ends in
// _test.cpp so that the test glob compiles it into test_collision; it is the only test file that
// includes FCL's headers.
#include "../../bench/peers/fcl_adapter.hpp"
#include "collision_fixtures.hpp"

namespace orthoset::test {

struct FclModel : fcl_adapter::FclMesh {};

std::shared_ptr<FclModel> fcl_model(const Mesh& m) {
  auto model = std::make_shared<FclModel>();
  fcl_adapter::fill(*model, m);
  return model;
}

double fcl_distance(const FclModel& a, const Pose& pa, const FclModel& b, const Pose& pb) {
  return fcl_adapter::distance(a, pa, b, pb);
}

bool fcl_collide(const FclModel& a, const Pose& pa, const FclModel& b, const Pose& pb,
                 std::vector<std::pair<int, int>>* pairs) {
  return fcl_adapter::collide(a, pa, b, pb, pairs);
}

}  // namespace orthoset::test
