#include "orthoset/collision/overlap.hpp"

#include "orthoset/collision/box_pair.hpp"
#include "orthoset/collision/traversal_stack.hpp"

namespace orthoset {

OverlapResult overlap(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b,
                      std::span<FacePair> pairs) {
  const Pose rel = pose_a.inverse() * pose_b;
  const auto na = a.nodes();
  const auto nb = b.nodes();
  const auto ta = a.triangles();
  const auto tb = b.triangles();
  OverlapResult r;
  TraversalStack<std::pair<int, int>> stack;
  stack.push({0, 0});
  while (!stack.empty()) {
    const auto [ia, ib] = stack.pop();
    const BvhNode& x = na[static_cast<size_t>(ia)];
    const BvhNode& y = nb[static_cast<size_t>(ib)];
    if (detail::box_separation(x, y, rel, 0.0) > 0.0) continue;
    if (x.leaf() && y.leaf()) {
      for (int j = y.first; j < y.first + y.count; ++j) {
        const Triangle tj = detail::map_triangle(rel, tb[static_cast<size_t>(j)]);
        for (int i = x.first; i < x.first + x.count; ++i) {
          if (!triangles_intersect(ta[static_cast<size_t>(i)], tj)) continue;
          r.overlapping = true;
          if (pairs.empty()) return r;
          if (static_cast<size_t>(r.num_pairs) == pairs.size()) {
            r.truncated = true;
            return r;
          }
          pairs[static_cast<size_t>(r.num_pairs++)] = {a.face_id(i), b.face_id(j)};
        }
      }
      continue;
    }
    if (!x.leaf() && (y.leaf() || x.radius >= y.radius)) {
      stack.push({x.first + 1, ib});
      stack.push({x.first, ib});
    } else {
      stack.push({ia, y.first + 1});
      stack.push({ia, y.first});
    }
  }
  return r;
}

}  // namespace orthoset
