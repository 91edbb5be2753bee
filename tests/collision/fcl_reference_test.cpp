// The FCL reference of the collision tests (declared in collision_fixtures.hpp). No test here: the
// name ends in _test.cpp so that the test glob compiles it into test_collision; it is the only file
// that includes FCL's headers.
#include <fcl/fcl.h>

#include "collision_fixtures.hpp"

namespace orthoset::test {

struct FclModel : fcl::BVHModel<fcl::OBBRSSd> {};

namespace {
fcl::Transform3d fcl_pose(const Pose& p) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = p.rotation;
  tf.translation() = p.translation;
  return tf;
}
}  // namespace

std::shared_ptr<FclModel> fcl_model(const Mesh& m) {
  auto model = std::make_shared<FclModel>();
  std::vector<fcl::Vector3d> v(m.positions.begin(), m.positions.end());
  std::vector<fcl::Triangle> t;
  t.reserve(m.faces.size());
  for (const Face& f : m.faces) t.emplace_back(f[0], f[1], f[2]);
  model->beginModel();
  model->addSubModel(v, t);
  model->endModel();
  return model;
}

double fcl_distance(const FclModel& a, const Pose& pa, const FclModel& b, const Pose& pb) {
  fcl::DistanceRequestd req;
  req.enable_nearest_points = true;
  fcl::DistanceResultd res;
  return fcl::distance(&a, fcl_pose(pa), &b, fcl_pose(pb), req, res);
}

bool fcl_collide(const FclModel& a, const Pose& pa, const FclModel& b, const Pose& pb,
                 std::vector<std::pair<int, int>>* pairs) {
  fcl::CollisionRequestd req(pairs ? 1000000 : 1, pairs != nullptr);
  fcl::CollisionResultd res;
  fcl::collide(&a, fcl_pose(pa), &b, fcl_pose(pb), req, res);
  if (pairs) {
    pairs->clear();
    for (size_t i = 0; i < res.numContacts(); ++i)
      pairs->emplace_back(res.getContact(i).b1, res.getContact(i).b2);
  }
  return res.isCollision();
}

}  // namespace orthoset::test
