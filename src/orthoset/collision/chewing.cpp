#include "orthoset/collision/chewing.hpp"

#include <numbers>
#include <vector>

namespace orthoset {

MovingBody opened_body(const MovingBody& closed, const ChewingPath& path) {
  const double open = path.open_deg * std::numbers::pi / 180.0;
  const Eigen::Matrix3d r_open = rotation_about(path.hinge_axis, open);
  MovingBody out = closed;
  out.start.rotation = r_open * closed.start.rotation;
  out.start.translation =
      path.hinge_point + r_open * (closed.start.translation - path.hinge_point) + path.glide;
  out.motion.pivot = path.hinge_point;
  out.motion.axis = path.hinge_axis;
  out.motion.angle_deg = -path.open_deg;
  out.motion.translation = -(rotation_about(path.hinge_axis, -open) * path.glide);
  return out;
}

ChewingResult chewing_contact(std::span<const MovingBody> upper, std::span<const MovingBody> lower,
                              const ChewingPath& path, const ContactQuery& query, ArchContacts& scratch) {
  std::vector<MovingBody> bodies;
  bodies.reserve(upper.size() + lower.size());
  for (const MovingBody& u : upper) {
    MovingBody still = u;
    still.motion = {};
    bodies.push_back(still);
  }
  for (const MovingBody& l : lower) bodies.push_back(opened_body(l, path));
  arch_contacts(bodies, query, scratch, static_cast<int>(upper.size()));
  ChewingResult r;
  if (scratch.first < 0) return r;
  const BodyPair p = scratch.pairs[static_cast<size_t>(scratch.first)];
  r.hit = true;
  r.contact = scratch.results[static_cast<size_t>(scratch.first)];
  r.toi = r.contact.toi;
  r.open_at_contact_deg = path.open_deg * (1.0 - r.toi);
  r.upper = p.a;
  r.lower = p.b - static_cast<int>(upper.size());
  return r;
}

}  // namespace orthoset
