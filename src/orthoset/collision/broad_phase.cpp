#include "orthoset/collision/broad_phase.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace orthoset {

namespace {
struct SweptSphere {
  Vec3 center;
  double radius;
};

SweptSphere swept_sphere(const MovingBody& body) {
  const BvhNode& root = body.bvh->root();
  const MotionBound m = motion_bound(body.motion, body.start);
  const Pose mid = pose_at(body.motion, body.start, 0.5);
  return {mid.apply(root.center), root.radius + 0.5 * m.speed(root.center, root.radius)};
}
}  // namespace

void swept_sphere_pairs(std::span<const MovingBody> bodies, double gap, std::vector<BodyPair>& out,
                        int split) {
  out.clear();
  const int n = static_cast<int>(bodies.size());
  SweptSphere spheres[64];
  const bool small = n <= 64;
  std::vector<SweptSphere> many;
  if (!small) many.resize(bodies.size());
  SweptSphere* s = small ? spheres : many.data();
  for (int i = 0; i < n; ++i) s[i] = swept_sphere(bodies[static_cast<size_t>(i)]);
  const int last_i = split > 0 ? std::min(split, n) : n;
  for (int i = 0; i < last_i; ++i) {
    for (int j = std::max(i + 1, split); j < n; ++j) {
      const double reach = s[i].radius + s[j].radius + gap;
      if ((s[i].center - s[j].center).squaredNorm() <= reach * reach) out.push_back({i, j});
    }
  }
}

void pair_contacts(std::span<const MovingBody> bodies, std::span<const BodyPair> pairs,
                   const ContactQuery& query, std::span<ContactResult> out) {
  ContactQuery q = query;
  q.cache = nullptr;
  tbb::parallel_for(size_t{0}, pairs.size(), [&](size_t k) {
    out[k] =
        time_of_contact(bodies[static_cast<size_t>(pairs[k].a)], bodies[static_cast<size_t>(pairs[k].b)], q);
  });
}

void arch_contacts(std::span<const MovingBody> bodies, const ContactQuery& query, ArchContacts& out,
                   int split) {
  swept_sphere_pairs(bodies, query.gap, out.pairs, split);
  out.results.resize(out.pairs.size());
  pair_contacts(bodies, out.pairs, query, out.results);
  out.first = -1;
  out.num_hits = 0;
  for (size_t k = 0; k < out.results.size(); ++k) {
    if (!out.results[k].hit) continue;
    ++out.num_hits;
    if (out.first < 0 || out.results[k].toi < out.results[static_cast<size_t>(out.first)].toi)
      out.first = static_cast<int>(k);
  }
}

}  // namespace orthoset
