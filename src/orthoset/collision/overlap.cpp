#include "orthoset/collision/overlap.hpp"

#include <array>
#include <limits>

#include "orthoset/collision/box_pair.hpp"
#include "orthoset/collision/traversal_stack.hpp"

namespace orthoset {

namespace {
struct NodePair {
  int a, b;
};

// Depth first; each split tests both children in one pass (the float node bound, 8 lanes where the
// CPU has them: node_overlaps2) and searches the child pair of closer bounding spheres first. The
// order matters: the search stops at the first intersecting triangle pair. Measured on the benchmark
// (docs/collision.md, round 8): the deeper box overlap first (the distance search's order) goes
// into the middle of a contact, where the surfaces lie side by side without crossing (molars at scan
// resolution: 193 node tests per query, against 126 with the spheres; fixed order: 80, but 119-268
// at 80k against 96-163).
struct Search {
  const Pose& rel;
  std::span<const BvhNode> na, nb;
  detail::NodeBoundFrame frame{rel};
  bool wide = false;
  int node_tests = 0;

  // The children of (x, y) that the bound does not separate, the closer spheres last (popped first).
  void push_children(const NodePair& e, const BvhNode& x, const BvhNode& y, TraversalStack<NodePair>* stack) {
    NodePair c[2];
    if (!x.leaf() && (y.leaf() || x.radius >= y.radius)) {
      c[0] = {x.first, e.b};
      c[1] = {x.first + 1, e.b};
    } else {
      c[0] = {e.a, y.first};
      c[1] = {e.a, y.first + 1};
    }
    const BvhNode& a0 = na[static_cast<size_t>(c[0].a)];
    const BvhNode& b0 = nb[static_cast<size_t>(c[0].b)];
    const BvhNode& a1 = na[static_cast<size_t>(c[1].a)];
    const BvhNode& b1 = nb[static_cast<size_t>(c[1].b)];
    node_tests += 2;
    const detail::OverlapKeys k =
        wide ? detail::node_overlaps2(a0, b0, a1, b1, frame) : detail::node_overlaps_f(a0, b0, a1, b1, frame);
    const size_t first = k.sphere[1] < k.sphere[0] ? 1 : 0;  // searched first, so pushed last
    if (!k.separated[1 - first]) stack->push(c[1 - first]);
    if (!k.separated[first]) stack->push(c[first]);
  }
};
}  // namespace

OverlapResult overlap(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b,
                      std::span<FacePair> pairs, const OverlapQuery& query) {
  const Pose rel = pose_a.inverse() * pose_b;
  Search s{rel, a.nodes(), b.nodes()};
  s.wide = query.lanes == NodeBoundLanes::kWidest && detail::wide_node_bound();
  const auto ta = a.triangles();
  const auto tb = b.triangles();
  OverlapResult r;
  TraversalStack<NodePair> stack;
  s.node_tests = 1;
  if (!(detail::node_lower_bound_f(s.na[0], s.nb[0], s.frame, std::numeric_limits<double>::min()) > 0.0))
    stack.push({0, 0});
  while (!stack.empty()) {
    const NodePair e = stack.pop();
    const BvhNode& x = s.na[static_cast<size_t>(e.a)];
    const BvhNode& y = s.nb[static_cast<size_t>(e.b)];
    if (!(x.leaf() && y.leaf())) {
      s.push_children(e, x, y, &stack);
      continue;
    }
    for (int j = y.first; j < y.first + y.count; ++j) {
      const Triangle tj = detail::map_triangle(rel, tb[static_cast<size_t>(j)]);
      for (int i = x.first; i < x.first + x.count; ++i) {
        ++r.triangle_tests;
        if (!triangles_intersect(ta[static_cast<size_t>(i)], tj)) continue;
        r.overlapping = true;
        if (pairs.empty() || static_cast<size_t>(r.num_pairs) == pairs.size()) {
          r.truncated = !pairs.empty();
          r.node_tests = s.node_tests;
          return r;
        }
        pairs[static_cast<size_t>(r.num_pairs++)] = {a.face_id(i), b.face_id(j)};
      }
    }
  }
  r.node_tests = s.node_tests;
  return r;
}

}  // namespace orthoset
