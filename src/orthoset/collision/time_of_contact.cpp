#include "orthoset/collision/time_of_contact.hpp"

#include <algorithm>
#include <cmath>

#include "orthoset/collision/box_pair.hpp"
#include "orthoset/collision/traversal_stack.hpp"

namespace orthoset {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Entry {
  int a, b;
  double key;  // lower bound on the time (from now) any triangle pair inside can reach the gap
};

struct Step {
  bool contact = false;          // a triangle pair within gap + tolerance now
  double dt = kInf;              // smallest safe advance found (≥ the threshold when none was smaller)
  int pair_a = -1, pair_b = -1;  // the pair that set dt (or the contact pair)
  double d = kInf;
  Vec3 pa = Vec3::Zero(), pb = Vec3::Zero();  // closest points of the contact pair (A frame)
};

struct Context {
  const Bvh& a;
  const Bvh& b;
  MotionBound ma, mb;
  double gap, tol;
};

double triangle_rho(const MotionBound& m, const Triangle& t) {
  return std::max({m.rho(t[0]), m.rho(t[1]), m.rho(t[2])});
}

// One advancement step at the poses pose_a, pose_b; pairs whose bound reaches `horizon` are ignored.
Step advance(const Context& c, const Pose& pose_a, const Pose& pose_b, double horizon,
             const DistanceCache* cache) {
  const Pose rel = pose_a.inverse() * pose_b;
  const auto na = c.a.nodes();
  const auto nb = c.b.nodes();
  const auto ta = c.a.triangles();
  const auto tb = c.b.triangles();
  Step s;
  s.dt = horizon;
  const Vec3 dtrans = c.ma.translation - c.mb.translation;

  auto leaf_pair = [&](int i, int j, const Triangle& tj) {
    Vec3 p, q;
    const double d = triangle_distance(ta[static_cast<size_t>(i)], tj, &p, &q);
    if (d - c.gap <= c.tol) {
      s.contact = true;
      s.d = d;
      s.pair_a = i;
      s.pair_b = j;
      s.pa = p;
      s.pb = q;
      return;
    }
    const Vec3 n = pose_a.rotation * ((q - p) / d);  // world, A -> B
    const double mu =
        dtrans.dot(n) +
        c.ma.omega * triangle_rho(c.ma, ta[static_cast<size_t>(i)]) * c.ma.axis_world.cross(n).norm() +
        c.mb.omega * triangle_rho(c.mb, tb[static_cast<size_t>(j)]) * c.mb.axis_world.cross(n).norm();
    if (!(mu > 0.0)) return;  // this pair cannot close along n
    const double dt = (d - c.gap) / mu;
    if (dt < s.dt) {
      s.dt = dt;
      s.pair_a = i;
      s.pair_b = j;
    }
  };

  if (cache && cache->tri_a >= 0 && cache->tri_b >= 0 && cache->tri_a < static_cast<int>(ta.size()) &&
      cache->tri_b < static_cast<int>(tb.size())) {
    leaf_pair(cache->tri_a, cache->tri_b, detail::map_triangle(rel, tb[static_cast<size_t>(cache->tri_b)]));
    if (s.contact) return s;
  }

  auto speed = [&](int ia, int ib) {
    const BvhNode& x = na[static_cast<size_t>(ia)];
    const BvhNode& y = nb[static_cast<size_t>(ib)];
    return c.ma.speed(x.center, x.radius) + c.mb.speed(y.center, y.radius);
  };
  auto key_of = [&](int ia, int ib) {
    const double mu = speed(ia, ib);
    const double enough = c.gap + s.dt * mu;  // beyond this distance the pair cannot beat s.dt
    const double lb =
        detail::node_lower_bound(na[static_cast<size_t>(ia)], nb[static_cast<size_t>(ib)], rel, enough);
    if (lb - c.gap <= 0.0) return 0.0;
    return mu > 0.0 ? (lb - c.gap) / mu : kInf;
  };

  TraversalStack<Entry> stack;
  stack.push({0, 0, key_of(0, 0)});
  while (!stack.empty()) {
    const Entry e = stack.pop();
    if (e.key >= s.dt) continue;
    const BvhNode& x = na[static_cast<size_t>(e.a)];
    const BvhNode& y = nb[static_cast<size_t>(e.b)];
    if (x.leaf() && y.leaf()) {
      for (int j = y.first; j < y.first + y.count; ++j) {
        const Triangle tj = detail::map_triangle(rel, tb[static_cast<size_t>(j)]);
        for (int i = x.first; i < x.first + x.count; ++i) {
          leaf_pair(i, j, tj);
          if (s.contact) return s;
        }
      }
      continue;
    }
    Entry c0, c1;
    if (!x.leaf() && (y.leaf() || x.radius >= y.radius)) {
      c0 = {x.first, e.b, 0.0};
      c1 = {x.first + 1, e.b, 0.0};
    } else {
      c0 = {e.a, y.first, 0.0};
      c1 = {e.a, y.first + 1, 0.0};
    }
    c0.key = key_of(c0.a, c0.b);
    c1.key = key_of(c1.a, c1.b);
    if (c0.key > c1.key) std::swap(c0, c1);
    if (c1.key < s.dt) stack.push(c1);
    if (c0.key < s.dt) stack.push(c0);
  }
  return s;
}

}  // namespace

ContactResult time_of_contact(const MovingBody& a, const MovingBody& b, const ContactQuery& query) {
  Context c{*a.bvh,
            *b.bvh,
            motion_bound(a.motion, a.start),
            motion_bound(b.motion, b.start),
            query.gap,
            std::max(query.tolerance, 0.0)};
  DistanceCache local;
  DistanceCache* cache = query.cache ? query.cache : &local;
  ContactResult r;
  double t = 0.0;
  for (int it = 0;; ++it) {
    const Pose pa = pose_at(a.motion, a.start, t);
    const Pose pb = pose_at(b.motion, b.start, t);
    const double horizon = 1.0 - t;
    const Step s = advance(c, pa, pb, horizon, cache);
    r.iterations = it + 1;
    if (s.pair_a >= 0) *cache = {s.pair_a, s.pair_b};
    if (s.contact || it + 1 >= query.max_iterations) {
      r.hit = true;
      r.toi = t;
      r.at_start = s.contact && t == 0.0;
      r.converged = s.contact;
      if (s.contact) {
        r.distance = s.d;
        r.point_a = pa.apply(s.pa);
        r.point_b = pa.apply(s.pb);
        const Vec3 d = r.point_b - r.point_a;
        if (d.norm() > 0.0) {
          r.normal = d.normalized();
        } else {
          const Triangle& tri = c.a.triangles()[static_cast<size_t>(s.pair_a)];
          r.normal = (pa.rotation * (tri[1] - tri[0]).cross(tri[2] - tri[0])).normalized();
        }
        r.face_a = c.a.face_id(s.pair_a);
        r.face_b = c.b.face_id(s.pair_b);
      } else {  // gave up: report where it stopped (still before any contact)
        const DistanceResult d = distance(c.a, pa, c.b, pb);
        r.distance = d.distance;
        r.point_a = d.point_a;
        r.point_b = d.point_b;
        r.normal = d.distance > 0.0 ? Vec3((d.point_b - d.point_a) / d.distance) : Vec3::Zero();
        r.face_a = d.face_a;
        r.face_b = d.face_b;
      }
      return r;
    }
    if (s.dt >= horizon) return r;  // no pair can reach the gap before t = 1
    // Advance by the safe step (a hair less, against rounding in the bound).
    t += s.dt * (1.0 - 1e-12);
  }
}

}  // namespace orthoset
