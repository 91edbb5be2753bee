#include "orthoset/collision/penetration.hpp"

namespace orthoset {

namespace {

bool in_box(const BvhNode& n, const Vec3& p) {
  const Vec3 q = n.axes.transpose() * (p - n.center);
  return (q.cwiseAbs().array() <= n.half.array()).all();
}

// Deepest vertex of `moving` inside `fixed` (points of moving mapped into fixed's frame by rel).
// Returns the depth (≥ 0) and the vertex and its closest surface point in fixed's frame.
double deepest(const Bvh& fixed, const Bvh& moving, const Pose& rel, Vec3* vertex, Vec3* surface) {
  double depth = 0.0;
  for (const Vec3& v : moving.vertices()) {
    const Vec3 p = rel.apply(v);
    if (!in_box(fixed.root(), p)) continue;
    Vec3 q;
    const double sd = signed_distance(fixed, p, &q);
    if (-sd > depth) {
      depth = -sd;
      *vertex = p;
      *surface = q;
    }
  }
  return depth;
}

}  // namespace

PenetrationResult penetration(const Bvh& a, const Pose& pose_a, const Bvh& b, const Pose& pose_b) {
  PenetrationResult r;
  if (!a.closed() || !b.closed()) return r;
  r.valid = true;
  Vec3 vb, sa, va, sb;
  const double db = deepest(a, b, pose_a.inverse() * pose_b, &vb, &sa);  // B's vertices inside A (A frame)
  const double da = deepest(b, a, pose_b.inverse() * pose_a, &va, &sb);  // A's vertices inside B (B frame)
  if (db <= 0.0 && da <= 0.0) return r;
  r.penetrating = true;
  if (db >= da) {
    r.depth = db;
    r.point_b = pose_a.apply(vb);
    r.point_a = pose_a.apply(sa);
    r.direction = (r.point_a - r.point_b).normalized();
  } else {
    r.depth = da;
    r.point_a = pose_b.apply(va);
    r.point_b = pose_b.apply(sb);
    r.direction = (r.point_a - r.point_b).normalized();
  }
  return r;
}

}  // namespace orthoset
