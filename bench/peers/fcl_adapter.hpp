// FCL 0.7 (libfcl-dev) as the peer and reference of the collision queries: our meshes and poses in
// FCL's types, and FCL's distance and discrete collision on them. Shared by bench/collision_bench.cpp
// and tests/collision/fcl_reference_test.cpp (both link FCL; orthoset_core does not).
#pragma once

#include <fcl/fcl.h>

#include <utility>
#include <vector>

#include "orthoset/collision/rigid_motion.hpp"
#include "orthoset/mesh/mesh.hpp"

namespace orthoset::fcl_adapter {

/// FCL's mesh hierarchy with its default volume for distance (OBB for overlap, RSS for distance).
using FclMesh = fcl::BVHModel<fcl::OBBRSSd>;

/// Fills `model` (fresh) with the triangles of `m`.
inline void fill(FclMesh& model, const Mesh& m) {
  std::vector<fcl::Vector3d> v(m.positions.begin(), m.positions.end());
  std::vector<fcl::Triangle> t;
  t.reserve(m.faces.size());
  for (const Face& f : m.faces) t.emplace_back(f[0], f[1], f[2]);
  model.beginModel();
  model.addSubModel(v, t);
  model.endModel();
}

inline fcl::Transform3d to_fcl(const Pose& p) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = p.rotation;
  tf.translation() = p.translation;
  return tf;
}

/// FCL's minimum distance (mm) between A and B at the poses (body -> world).
inline double distance(const FclMesh& a, const Pose& pa, const FclMesh& b, const Pose& pb) {
  fcl::DistanceRequestd req;
  req.enable_nearest_points = true;
  fcl::DistanceResultd res;
  return fcl::distance(&a, to_fcl(pa), &b, to_fcl(pb), req, res);
}

/// FCL's discrete collision: true when A and B intersect at the poses; with `pairs`, every
/// intersecting (triangle of A, triangle of B) pair, else it stops at the first.
inline bool collide(const FclMesh& a, const Pose& pa, const FclMesh& b, const Pose& pb,
                    std::vector<std::pair<int, int>>* pairs = nullptr) {
  fcl::CollisionRequestd req(pairs ? 1000000 : 1, pairs != nullptr);
  fcl::CollisionResultd res;
  fcl::collide(&a, to_fcl(pa), &b, to_fcl(pb), req, res);
  if (pairs) {
    pairs->clear();
    for (size_t i = 0; i < res.numContacts(); ++i)
      pairs->emplace_back(res.getContact(i).b1, res.getContact(i).b2);
  }
  return res.isCollision();
}

}  // namespace orthoset::fcl_adapter
