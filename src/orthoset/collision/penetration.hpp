// Penetration depth and direction of two overlapping closed solids (for contact forces).
//
// Depth here is the pointwise penetration depth: the largest depth of a vertex of one solid inside
// the other, measured as its distance to the other's surface (signed by angle-weighted
// pseudo-normals). It is a lower bound on the translational penetration depth (a point at depth d
// cannot leave by a translation shorter than d) and equals it when the deepest feature is a vertex
// (vertex-face contact, the usual case between finely tessellated teeth). The direction is the one
// B moves along to take that vertex out (world, unit).
#pragma once

#include "orthoset/collision/bvh.hpp"
#include "orthoset/collision/rigid_motion.hpp"

namespace orthoset {

struct PenetrationResult {
  bool valid = false;             ///< both hierarchies closed(): inside/outside is defined
  bool penetrating = false;       ///< some vertex of one solid lies strictly inside the other
  double depth = 0.0;             ///< mm, ≥ 0
  Vec3 direction = Vec3::Zero();  ///< unit (world): translating B by depth·direction frees the deepest vertex
  Vec3 point_a = Vec3::Zero();    ///< deepest point pair (world, mm): on or in A ...
  Vec3 point_b = Vec3::Zero();    ///< ... and on or in B
};

/// Pointwise penetration depth at the given poses. Tests only the vertices that lie in the other
/// solid's root box: O(k log n) for k such vertices. No allocation, no exceptions.
PenetrationResult penetration(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b);

}  // namespace orthoset
