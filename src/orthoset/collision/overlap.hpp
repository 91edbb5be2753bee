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

struct OverlapQuery {
  NodeBoundLanes lanes = NodeBoundLanes::kWidest;
};

struct OverlapResult {
  bool overlapping = false;  ///< some triangle of A intersects some triangle of B
  int num_pairs = 0;         ///< pairs written to the output span
  bool truncated = false;    ///< more intersecting pairs exist than the span holds
  int node_tests = 0;        ///< node-pair bounds evaluated (a measure of the work, for benchmarks)
  int triangle_tests = 0;    ///< triangle-pair intersection tests
};

/// Surface intersection test at the given poses (body -> world). With an empty `pairs` it stops at the
/// first intersecting pair; otherwise it writes up to pairs.size() intersecting face pairs (in no
/// particular order) and reports whether there were more. A solid entirely inside the other without
/// touching its surface is not an intersection here (see penetration.hpp). Depth first over the node
/// pairs that the float node bound (box_pair.hpp) does not separate, the child pair of deeper overlap
/// first. No allocation.
OverlapResult overlap(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b,
                      std::span<FacePair> pairs = {}, const OverlapQuery& query = {});

}  // namespace orthoset
