// Whole-arch collision: all tooth pairs of one or both arches over one step transition, in one call.
//
// Broad phase: each body's root bounding sphere swept over t ∈ [0, 1] is bounded by the sphere at
// the pose of t = 1/2 grown by half the largest displacement of any of its points (motion bound);
// pairs whose swept spheres come within the gap go on to time_of_contact, in parallel over the
// machine's cores (TBB).
#pragma once

#include <span>
#include <vector>

#include "orthoset/collision/time_of_contact.hpp"

namespace orthoset {

struct BodyPair {
  int a = -1;  ///< index into the bodies
  int b = -1;
  friend bool operator==(const BodyPair&, const BodyPair&) = default;
};

/// Writes into `out` (cleared) every pair i < j whose swept bounding spheres come within `gap` (mm).
/// When `split` > 0, only pairs with i < split ≤ j (across two groups, e.g. upper x lower arch).
/// O(n²) sphere tests (n ≤ 32 teeth per arch pair: ~500 tests, below a microsecond each).
void swept_sphere_pairs(std::span<const MovingBody> bodies, double gap, std::vector<BodyPair>& out,
                        int split = 0);

/// Time of first contact of every listed pair, in parallel; out[k] for pairs[k] (sizes must match).
/// The query's cache is not used (one cache would be shared by all pairs).
void pair_contacts(std::span<const MovingBody> bodies, std::span<const BodyPair> pairs,
                   const ContactQuery& query, std::span<ContactResult> out);

/// Candidate pairs and their contacts; reuse one across calls so that its buffers are not reallocated.
struct ArchContacts {
  std::vector<BodyPair> pairs;         ///< candidate pairs after the broad phase
  std::vector<ContactResult> results;  ///< results[k] for pairs[k]
  int first = -1;                      ///< index of the earliest hit in pairs (-1: none)
  int num_hits = 0;
};

/// Broad phase + time of first contact for all pairs of `bodies` (teeth of one or both arches, each
/// with its own motion over the step), into `out`. `split` as in swept_sphere_pairs.
void arch_contacts(std::span<const MovingBody> bodies, const ContactQuery& query, ArchContacts& out,
                   int split = 0);

}  // namespace orthoset
