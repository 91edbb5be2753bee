// Continuous collision: the time of first contact of two solids that both move by the seed paper's
// rigid motion (rigid_motion.hpp) over t ∈ [0, 1], with an optional safety gap.
//
// Method: conservative advancement over the two hierarchies (in the spirit of C2A, Tang, Kim &
// Manocha 2009). At the current time t, one traversal finds, over every triangle pair (a, b), a lower
// bound on the time it needs to close its distance d to the gap:
//   Δt(a, b) = (d − gap) / μ(a, b),
// μ being a bound on how fast the pair can approach along its closest direction n
//   μ = (T_A − T_B)·n + ω_A·ρ_A·|u_A × n| + ω_B·ρ_B·|u_B × n|
// (T the translations, ω the angles in radians, u the axes, ρ the largest distance of the triangle's
// vertices from the body's rotation axis: rotation keeps it, so this holds at every time). Node pairs
// are pruned with the isotropic bound (lb − gap) / (|T_A| + ω_A·ρ_A(node) + |T_B| + ω_B·ρ_B(node)),
// and with the same directional bound along their best separating axis and their centre line, whose
// rotational part may also use the node centre's lever about the axis now plus the angle left to
// turn (the smaller is taken); each never exceeds the Δt of a triangle pair inside. A node pair
// farther apart than its size is not descended (its bound is its advance). Time advances by the
// smallest bound, so the distance never drops below the gap; it stops when a triangle pair is within
// gap + tolerance. That is ContactMethod::kAdvancement; the default, kEventQueue, uses the same
// bounds but keeps node pairs in a priority queue by the absolute time before which they cannot touch
// and re-evaluates each only when that time comes (see ContactMethod).
//
// Guarantee (the tolerance is in distance): when hit, the returned toi is never later than the first
// time the true distance reaches the gap, and the distance at toi lies in [gap, gap + tolerance]
// (up to floating-point rounding, ~1e-12 mm). When not hit, the distance stays above the gap over the
// whole motion. A pair already within gap + tolerance at t = 0 returns toi = 0.
#pragma once

#include <limits>

#include "orthoset/collision/bvh.hpp"
#include "orthoset/collision/distance.hpp"
#include "orthoset/collision/rigid_motion.hpp"

namespace orthoset {

/// One solid in motion: its hierarchy (body frame), its pose at t = 0 and its motion over t ∈ [0, 1].
struct MovingBody {
  const Bvh* bvh = nullptr;
  Pose start;
  RigidMotion motion;
};

/// How the time of contact is searched (both give the guarantee of the file comment).
enum class ContactMethod {
  /// Node pairs in a priority queue by the earliest time they could touch: each is re-evaluated only
  /// when that time comes (a pair far from contact is evaluated once). Default: measured faster.
  kEventQueue,
  /// Conservative advancement: one traversal of both hierarchies per step, all pairs at one time.
  kAdvancement,
};

struct ContactQuery {
  double gap = 0.0;           ///< mm: safety gap; contact = distance reaching this value
  double tolerance = 1e-3;    ///< mm: distance at the returned time is within gap + tolerance
  int max_iterations = 2000;  ///< advancement steps (kEventQueue: 256 node-pair events each) before giving up
                              ///< (the result stays conservative)
  DistanceCache* cache = nullptr;  ///< optional coherence between successive queries on this pair
  ContactMethod method = ContactMethod::kEventQueue;
  NodeBoundLanes lanes = NodeBoundLanes::kWidest;  ///< node-pair bound code (distance.hpp)
};

struct ContactResult {
  bool hit = false;  ///< the distance reaches gap (+ tolerance) for some t ∈ [0, 1]
  double toi = 1.0;  ///< time of first contact in [0, 1] (1 when no hit)
  double distance = std::numeric_limits<double>::infinity();  ///< mm at toi (hit only): ≤ gap + tolerance
  Vec3 point_a = Vec3::Zero();  ///< closest point on A at toi (world, mm; hit only)
  Vec3 point_b = Vec3::Zero();  ///< closest point on B at toi (world, mm; hit only)
  Vec3 normal = Vec3::Zero();   ///< unit contact normal from A towards B at toi (world; hit only)
  int face_a = -1;              ///< mesh faces holding the contact points (hit only)
  int face_b = -1;
  bool at_start = false;  ///< already within gap + tolerance at t = 0 (overlapping or touching)
  bool converged = true;  ///< false: stopped after max_iterations; toi is still ≤ the true contact
  int iterations = 0;     ///< advancement steps (kAdvancement) or node-pair events (kEventQueue) taken
};

/// Time of first contact between A and B (see the file comment for the guarantee). No allocation,
/// no exceptions; bvh pointers must be set.
ContactResult time_of_contact(const MovingBody& a, const MovingBody& b, const ContactQuery& query = {});

}  // namespace orthoset
