// Minimum distance between two posed rigid solids, with the closest points.
#pragma once

#include <limits>

#include "orthoset/collision/bvh.hpp"
#include "orthoset/collision/rigid_motion.hpp"

namespace orthoset {

/// Coherence between successive queries on one pair: the last closest triangle pair (indices into
/// Bvh::triangles()) seeds the next query's upper bound. Optional; reset with {}.
struct DistanceCache {
  int tri_a = -1;
  int tri_b = -1;
};

struct DistanceQuery {
  double tolerance = 0.0;          ///< mm: the reported distance exceeds the true one by at most this
  DistanceCache* cache = nullptr;  ///< optional coherence cache, read and updated
  NodeBoundLanes lanes = NodeBoundLanes::kWidest;
};

struct DistanceResult {
  double distance = std::numeric_limits<double>::infinity();  ///< mm; 0 when the surfaces intersect
  Vec3 point_a = Vec3::Zero();                                ///< closest point on A (world, mm)
  Vec3 point_b = Vec3::Zero();                                ///< closest point on B (world, mm)
  int face_a = -1;                                            ///< mesh face of A holding point_a
  int face_b = -1;                                            ///< mesh face of B holding point_b
  int node_tests = 0;  ///< node-pair bounds evaluated (a measure of the work, for benchmarks)
};

/// Exact (to `tolerance`, else to floating point) minimum distance between the surfaces of A and B at
/// the given poses (body -> world). Surfaces may be open. No allocation, no exceptions.
DistanceResult distance(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b,
                        const DistanceQuery& query = {});

}  // namespace orthoset
