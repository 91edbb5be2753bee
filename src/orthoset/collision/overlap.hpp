// Discrete overlap of two posed rigid solids: yes/no and the intersecting triangle pairs.
#pragma once

#include <span>

#include "orthoset/collision/bvh.hpp"
#include "orthoset/collision/rigid_motion.hpp"

namespace orthoset {

/// A pair of intersecting mesh faces (face indices of the meshes the hierarchies were built from).
struct FacePair {
  int face_a = -1;
  int face_b = -1;
  friend bool operator==(const FacePair&, const FacePair&) = default;
};

struct OverlapResult {
  bool overlapping = false;  ///< some triangle of A intersects some triangle of B
  int num_pairs = 0;         ///< pairs written to the output span
  bool truncated = false;    ///< more intersecting pairs exist than the span holds
};

/// Surface intersection test at the given poses (body -> world). With an empty `pairs` it stops at the
/// first intersecting pair; otherwise it writes up to pairs.size() intersecting face pairs (in no
/// particular order) and reports whether there were more. A solid entirely inside the other without
/// touching its surface is not an intersection here (see penetration.hpp). No allocation.
OverlapResult overlap(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b,
                      std::span<FacePair> pairs = {});

}  // namespace orthoset
