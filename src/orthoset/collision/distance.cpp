#include "orthoset/collision/distance.hpp"

#include <array>

#include "orthoset/collision/box_pair.hpp"
#include "orthoset/collision/traversal_stack.hpp"

namespace orthoset {

namespace {
struct PairEntry {
  int a, b;
  double lb;
};

constexpr int kHeapCapacity = 1024;
using PairHeap = FixedHeap<PairEntry, &PairEntry::lb, kHeapCapacity>;

struct Search {
  const Pose& rel;
  std::span<const BvhNode> na, nb;
  std::span<const Triangle> ta, tb;
  std::span<const Vec3> na_tri, nb_tri;  // the triangles' unit normals (body frames)
  double tol;
  detail::NodeBoundFrame frame{rel};  // the relative pose's rotation in float, once per query
  bool wide = false;                  // both children's bounds in one 8-lane pass (AVX2; set from the query)
  double best = std::numeric_limits<double>::infinity();
  int best_a = -1, best_b = -1;
  Vec3 pa = Vec3::Zero(), pb = Vec3::Zero();
  int node_tests = 0;

  void keep(double d, int i, int j, const Vec3& p, const Vec3& q) {
    if (d < best) {
      best = d;
      best_a = i;
      best_b = j;
      pa = p;
      pb = q;
    }
  }

  void test_pair(int i, int j) {
    Vec3 p, q;
    const double d = triangle_distance(ta[static_cast<size_t>(i)],
                                       detail::map_triangle(rel, tb[static_cast<size_t>(j)]), &p, &q);
    keep(d, i, j, p, q);
  }

  // The plane bound from the stored unit normals; a pair it shows apart (> 0) skips the intersection test.
  void leaves(const BvhNode& x, const BvhNode& y) {
    for (int j = y.first; j < y.first + y.count; ++j) {
      const Triangle tj = detail::map_triangle(rel, tb[static_cast<size_t>(j)]);
      const Vec3 nj = rel.rotation * nb_tri[static_cast<size_t>(j)];
      for (int i = x.first; i < x.first + x.count; ++i) {
        const Triangle& ti = ta[static_cast<size_t>(i)];
        const double plane = triangle_plane_bound(ti, na_tri[static_cast<size_t>(i)], tj, nj);
        if (plane >= best - tol) continue;
        Vec3 p, q;
        keep(plane > 0.0 ? separated_triangle_distance(ti, tj, &p, &q, best)
                         : triangle_distance(ti, tj, &p, &q, best),
             i, j, p, q);
      }
    }
  }

  // The two children of the split of (x, y), with their bounds, the smaller first.
  void children(const PairEntry& e, const BvhNode& x, const BvhNode& y, PairEntry* c0, PairEntry* c1) {
    const bool split_a = !x.leaf() && (y.leaf() || x.radius >= y.radius);
    if (split_a) {
      *c0 = {x.first, e.b, 0.0};
      *c1 = {x.first + 1, e.b, 0.0};
    } else {
      *c0 = {e.a, y.first, 0.0};
      *c1 = {e.a, y.first + 1, 0.0};
    }
    node_tests += 2;
    const BvhNode& a0 = na[static_cast<size_t>(c0->a)];
    const BvhNode& b0 = nb[static_cast<size_t>(c0->b)];
    const BvhNode& a1 = na[static_cast<size_t>(c1->a)];
    const BvhNode& b1 = nb[static_cast<size_t>(c1->b)];
    if (wide) {
      const std::array<double, 2> lb = detail::node_lower_bounds2(a0, b0, a1, b1, frame, best - tol);
      c0->lb = lb[0];
      c1->lb = lb[1];
    } else {
      c0->lb = detail::distance_lower_bound_f(a0, b0, frame, best - tol);
      c1->lb = detail::distance_lower_bound_f(a1, b1, frame, best - tol);
    }
    if (c0->lb > c1->lb) std::swap(*c0, *c1);
  }

  // Depth first from `start` (closer child first).
  void depth_first(const PairEntry& start) {
    TraversalStack<PairEntry> stack;
    stack.push(start);
    while (!stack.empty() && best > 0.0) {
      const PairEntry e = stack.pop();
      if (e.lb >= best - tol) continue;
      const BvhNode& x = na[static_cast<size_t>(e.a)];
      const BvhNode& y = nb[static_cast<size_t>(e.b)];
      if (x.leaf() && y.leaf()) {
        leaves(x, y);
        continue;
      }
      PairEntry c0, c1;
      children(e, x, y, &c0, &c1);
      if (c1.lb < best - tol) stack.push(c1);
      if (c0.lb < best - tol) stack.push(c0);
    }
  }

  // Best first: the pair of smallest bound is split next, so that no pair whose bound reaches the
  // final distance is split; but the closer child of a split is followed at once (a dive to a leaf:
  // an upper bound early, so that the bounds exit early), the other waits in the heap. A pair that
  // finds the heap full is searched depth first instead.
  void best_first(const PairEntry& root) {
    PairHeap heap;
    PairEntry e = root;
    for (;;) {
      if (best > 0.0 && e.lb < best - tol) {  // 0: the surfaces intersect, nothing is closer
        const BvhNode& x = na[static_cast<size_t>(e.a)];
        const BvhNode& y = nb[static_cast<size_t>(e.b)];
        if (x.leaf() && y.leaf()) {
          leaves(x, y);
        } else {
          PairEntry c0, c1;
          children(e, x, y, &c0, &c1);
          if (c1.lb < best - tol) {
            if (heap.full())
              depth_first(c1);
            else
              heap.push(c1);
          }
          e = c0;
          continue;
        }
      }
      if (heap.empty() || !(best > 0.0) || heap.top().lb >= best - tol) return;
      e = heap.pop();
    }
  }
};
}  // namespace

DistanceResult distance(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b,
                        const DistanceQuery& query) {
  const Pose rel = pose_a.inverse() * pose_b;
  Search s{rel,           a.nodes(),        b.nodes(),        a.triangles(),
           b.triangles(), a.face_normals(), b.face_normals(), query.tolerance};
  s.wide = query.lanes == NodeBoundLanes::kWidest && detail::wide_node_bound();
  DistanceCache* cache = query.cache;
  if (cache && cache->tri_a >= 0 && cache->tri_b >= 0 && cache->tri_a < static_cast<int>(s.ta.size()) &&
      cache->tri_b < static_cast<int>(s.tb.size()))
    s.test_pair(cache->tri_a, cache->tri_b);
  s.node_tests = 1;
  const PairEntry root{0, 0, detail::distance_lower_bound_f(s.na[0], s.nb[0], s.frame, s.best - s.tol)};
  s.best_first(root);
  DistanceResult r;
  r.distance = s.best;
  r.point_a = pose_a.apply(s.pa);
  r.point_b = pose_a.apply(s.pb);
  r.face_a = s.best_a >= 0 ? a.face_id(s.best_a) : -1;
  r.face_b = s.best_b >= 0 ? b.face_id(s.best_b) : -1;
  r.node_tests = s.node_tests;
  if (cache) *cache = {s.best_a, s.best_b};
  return r;
}

}  // namespace orthoset
