#include "orthoset/collision/time_of_contact.hpp"

#include <algorithm>
#include <cmath>

#include "orthoset/collision/box_pair.hpp"
#include "orthoset/collision/traversal_stack.hpp"

namespace orthoset {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A node pair farther apart than this many times the sum of its radii is not descended: its own
// bound becomes its advance (measured on tooth pairs: 1 is ~2x faster than always descending).
constexpr double kFrontierRatio = 1.0;

struct Entry {
  int a, b;
  double key;  // lower bound on the time (from now) any triangle pair inside can reach the gap
  double lb;   // lower bound on the distance (mm)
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

  auto directional_mu = [&](const Vec3& n, double rho_a, double rho_b) {  // n: world, A -> B
    return dtrans.dot(n) + c.ma.omega * rho_a * c.ma.axis_world.cross(n).norm() +
           c.mb.omega * rho_b * c.mb.axis_world.cross(n).norm();
  };
  auto leaf_pair = [&](int i, int j, const Triangle& tj) {
    const Triangle& ti = ta[static_cast<size_t>(i)];
    const double rho_a = triangle_rho(c.ma, ti), rho_b = triangle_rho(c.mb, tb[static_cast<size_t>(j)]);
    {  // cheap skip: the separation along one triangle's plane normal bounds the time as well
      Vec3 n;
      const double lb = triangle_plane_bound(ti, tj, &n);
      if (lb - c.gap > c.tol) {
        const double mu = directional_mu(pose_a.rotation * n, rho_a, rho_b);
        if (!(mu > 0.0) || (lb - c.gap) / mu >= s.dt) return;
      }
    }
    Vec3 p, q;
    const double d = triangle_distance(ti, tj, &p, &q);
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
    const double mu = directional_mu(n, rho_a, rho_b);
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

  // Lower bound on the time any triangle pair of nodes (ia, ib) needs to reach the gap: the largest of
  // the isotropic bound and the directional bounds along the best separating axis and the centre line
  // (each valid: the separation along a fixed direction L shrinks at most at rate
  // (T_A − T_B)·L + ω_A·ρ_A·|u_A × L| + ω_B·ρ_B·|u_B × L|, ρ over the node's sphere).
  auto key_of = [&](int ia, int ib, double* lb_out) {
    const BvhNode& x = na[static_cast<size_t>(ia)];
    const BvhNode& y = nb[static_cast<size_t>(ib)];
    const double rho_a = c.ma.rho(x.center) + x.radius;
    const double rho_b = c.mb.rho(y.center) + y.radius;
    Vec3 line;
    double sep_sphere;
    const double sep_line = std::max(detail::centre_line_separation(x, y, rel, &line, &sep_sphere), 0.0);
    sep_sphere = std::max(sep_sphere, sep_line);  // both separations along the centre line
    Vec3 axis;
    const double sep_box = detail::box_separation_axis(x, y, rel, &axis);
    const double lb = std::max(sep_sphere, sep_box);
    *lb_out = lb;
    if (lb - c.gap <= 0.0) return 0.0;
    auto directional = [&](const Vec3& l_body, double sep) {
      const Vec3 l = pose_a.rotation * l_body;
      const double mu = dtrans.dot(l) + c.ma.omega * rho_a * c.ma.axis_world.cross(l).norm() +
                        c.mb.omega * rho_b * c.mb.axis_world.cross(l).norm();
      return mu > 0.0 ? (sep - c.gap) / mu : kInf;
    };
    const double mu_iso =
        c.ma.translation_norm + c.ma.omega * rho_a + c.mb.translation_norm + c.mb.omega * rho_b;
    double key = mu_iso > 0.0 ? (lb - c.gap) / mu_iso : kInf;
    if (sep_box - c.gap > 0.0) key = std::max(key, directional(axis, sep_box));
    if (sep_sphere - c.gap > 0.0) key = std::max(key, directional(line, sep_sphere));
    return key;
  };

  TraversalStack<Entry> stack;
  Entry root{0, 0, 0.0, 0.0};
  root.key = key_of(0, 0, &root.lb);
  stack.push(root);
  while (!stack.empty()) {
    const Entry e = stack.pop();
    if (e.key >= s.dt) continue;
    const BvhNode& x = na[static_cast<size_t>(e.a)];
    const BvhNode& y = nb[static_cast<size_t>(e.b)];
    // Far from each other compared with their size, the nodes' own bound is close to what their
    // triangles would give: take it as this pair's advance instead of descending (sound: the key
    // never exceeds the time any pair inside needs).
    if (e.lb - c.gap > kFrontierRatio * (x.radius + y.radius)) {
      s.dt = std::min(s.dt, e.key);
      continue;
    }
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
      c0 = {x.first, e.b, 0.0, 0.0};
      c1 = {x.first + 1, e.b, 0.0, 0.0};
    } else {
      c0 = {e.a, y.first, 0.0, 0.0};
      c1 = {e.a, y.first + 1, 0.0, 0.0};
    }
    c0.key = key_of(c0.a, c0.b, &c0.lb);
    c1.key = key_of(c1.a, c1.b, &c1.lb);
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
