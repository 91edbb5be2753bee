#include "orthoset/collision/distance.hpp"

#include "orthoset/collision/box_pair.hpp"
#include "orthoset/collision/traversal_stack.hpp"

namespace orthoset {

namespace {
struct PairEntry {
  int a, b;
  double lb;
};
}  // namespace

DistanceResult distance(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b,
                        const DistanceQuery& query) {
  const Pose rel = pose_a.inverse() * pose_b;
  const auto na = a.nodes();
  const auto nb = b.nodes();
  const auto ta = a.triangles();
  const auto tb = b.triangles();
  double best = std::numeric_limits<double>::infinity();
  int best_a = -1, best_b = -1;
  Vec3 pa = Vec3::Zero(), pb = Vec3::Zero();

  auto test_pair = [&](int i, int j) {
    Vec3 x, y;
    const double d = triangle_distance(ta[static_cast<size_t>(i)],
                                       detail::map_triangle(rel, tb[static_cast<size_t>(j)]), &x, &y);
    if (d < best) {
      best = d;
      best_a = i;
      best_b = j;
      pa = x;
      pb = y;
    }
  };
  DistanceCache* cache = query.cache;
  if (cache && cache->tri_a >= 0 && cache->tri_b >= 0 && cache->tri_a < static_cast<int>(ta.size()) &&
      cache->tri_b < static_cast<int>(tb.size()))
    test_pair(cache->tri_a, cache->tri_b);

  const double tol = query.tolerance;
  TraversalStack<PairEntry> stack;
  stack.push({0, 0, detail::node_lower_bound(na[0], nb[0], rel, best - tol)});
  while (!stack.empty() && best > 0.0) {
    const PairEntry e = stack.pop();
    if (e.lb >= best - tol) continue;
    const BvhNode& x = na[static_cast<size_t>(e.a)];
    const BvhNode& y = nb[static_cast<size_t>(e.b)];
    if (x.leaf() && y.leaf()) {
      for (int j = y.first; j < y.first + y.count; ++j) {
        const Triangle tj = detail::map_triangle(rel, tb[static_cast<size_t>(j)]);
        for (int i = x.first; i < x.first + x.count; ++i) {
          Vec3 p, q, n;
          if (triangle_plane_bound(ta[static_cast<size_t>(i)], tj, &n) >= best - tol) continue;
          const double d = triangle_distance(ta[static_cast<size_t>(i)], tj, &p, &q);
          if (d < best) {
            best = d;
            best_a = i;
            best_b = j;
            pa = p;
            pb = q;
          }
        }
      }
      continue;
    }
    const bool split_a = !x.leaf() && (y.leaf() || x.radius >= y.radius);
    PairEntry c0, c1;
    if (split_a) {
      c0 = {x.first, e.b, 0.0};
      c1 = {x.first + 1, e.b, 0.0};
    } else {
      c0 = {e.a, y.first, 0.0};
      c1 = {e.a, y.first + 1, 0.0};
    }
    c0.lb = detail::node_lower_bound(na[static_cast<size_t>(c0.a)], nb[static_cast<size_t>(c0.b)], rel,
                                     best - tol);
    c1.lb = detail::node_lower_bound(na[static_cast<size_t>(c1.a)], nb[static_cast<size_t>(c1.b)], rel,
                                     best - tol);
    if (c0.lb > c1.lb) std::swap(c0, c1);
    if (c1.lb < best - tol) stack.push(c1);
    if (c0.lb < best - tol) stack.push(c0);
  }
  DistanceResult r;
  r.distance = best;
  r.point_a = pose_a.apply(pa);
  r.point_b = pose_a.apply(pb);
  r.face_a = best_a >= 0 ? a.face_id(best_a) : -1;
  r.face_b = best_b >= 0 ? b.face_id(best_b) : -1;
  if (cache) *cache = {best_a, best_b};
  return r;
}

}  // namespace orthoset
