// Chewing: the lower arch closing against the upper one along a hinge rotation, optionally with a
// protrusive or lateral glide, until the first contact (the seed paper's continuous detection during
// chewing).
#pragma once

#include <span>

#include "orthoset/collision/broad_phase.hpp"

namespace orthoset {

/// The lower teeth are given in their closed pose; the path starts opened: every point x of the lower
/// arch starts at c + Rot(u, open_deg)·(x − c) + glide and closes to x at t = 1 along
///   x(t) = c + Rot(u, −t·open_deg)·(x_open − c) + t·T,  T = −Rot(u, −open_deg)·glide.
struct ChewingPath {
  Vec3 hinge_point = Vec3::Zero();  ///< mm, a point of the hinge (condylar) axis
  Vec3 hinge_axis = Vec3::UnitX();  ///< unit; opening is the positive rotation about it
  double open_deg = 10.0;           ///< degrees, opening at t = 0
  Vec3 glide = Vec3::Zero();        ///< mm, protrusive/lateral offset of the open position
};

struct ChewingResult {
  bool hit = false;
  double toi = 1.0;                  ///< time of first contact along the closing path
  double open_at_contact_deg = 0.0;  ///< opening left at the contact: open_deg·(1 − toi)
  int upper = -1;                    ///< index into upper of the touching pair
  int lower = -1;                    ///< index into lower
  ContactResult contact;             ///< points, normal (from upper to lower tooth), faces
};

/// First contact between any upper and any lower tooth while the lower arch closes along `path`.
/// upper[i].motion is ignored (the upper arch stands still at its start pose); lower[j].start is the
/// closed pose, lower[j].motion is ignored. `scratch` keeps buffers between calls.
ChewingResult chewing_contact(std::span<const MovingBody> upper, std::span<const MovingBody> lower,
                              const ChewingPath& path, const ContactQuery& query, ArchContacts& scratch);

/// The pose at t = 0 and the closing motion of a body whose closed pose is `closed` (see ChewingPath).
MovingBody opened_body(const MovingBody& closed, const ChewingPath& path);

}  // namespace orthoset
