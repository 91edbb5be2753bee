#include "orthoset/collision/time_of_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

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
  bool wide;  // the 8-lane node bounds (ContactQuery::lanes and the CPU)
};

double triangle_rho(const MotionBound& m, const Triangle& t) {
  return std::max({m.rho(t[0]), m.rho(t[1]), m.rho(t[2])});
}

struct LeafStep {
  bool contact = false;                       // within gap + tolerance now
  double dt = kInf;                           // else: safe advance (kInf: it cannot close)
  double d = kInf;                            // distance (when computed)
  Vec3 pa = Vec3::Zero(), pb = Vec3::Zero();  // closest points (A frame; contact only)
};

// Bounds at one time: the relative pose and the bodies' orientations at that time.
class Evaluator {
 public:
  explicit Evaluator(const Context& c)
      : c_(c), dtrans_(c.ma.translation - c.mb.translation), na_(c.a.nodes()), nb_(c.b.nodes()) {}
  Evaluator(const Evaluator&) = delete;  // frame_ refers to rel
  Evaluator& operator=(const Evaluator&) = delete;

  // The poses at time t.
  void at(const Pose& pose_a, const Pose& pose_b, double t) {
    rel = pose_a.inverse() * pose_b;
    frame_.refresh();
    rot_a_ = pose_a.rotation;
    left_a_ = c_.ma.omega * (1.0 - t);
    left_b_ = c_.mb.omega * (1.0 - t);
  }

  Pose rel;  // B body -> A body

 private:
  detail::NodeBoundFrame frame_{rel};  // rel's rotation in float, for the float node bound

 public:
  // Bound on how fast the separation along world unit direction n (A -> B) can shrink, for points of
  // A and B at most rho_a, rho_b from their rotation axes.
  double mu(const Vec3& n, double rho_a, double rho_b) const {
    return dtrans_.dot(n) + c_.ma.omega * rho_a * c_.ma.axis_world.cross(n).norm() +
           c_.mb.omega * rho_b * c_.mb.axis_world.cross(n).norm();
  }

  // As mu, along a unit direction l of A's body frame, for the points of nodes x and y: the rotation
  // moves a point p along l at most at ω·w·(l × u) (w = p − pivot, u the axis oriented with the
  // turn), which over the node's sphere is at most ω·[(c − pivot)·(l × u) + r·|l × u|] now and grows
  // by at most ω·(angle left)·ρ(c)·|l × u| until t = 1 (the centre turns by at most that angle about
  // the axis); the smaller of that and the isotropic ω·(ρ(c) + r)·|l × u| is taken.
  double mu_nodes(const Vec3& l, const BvhNode& x, const BvhNode& y, double rho_xc, double rho_yc) const {
    double m = dtrans_.dot(rot_a_ * l);
    const Vec3 ka = l.cross(c_.ma.spin_body);
    const double sa = ka.norm();
    const double near_a = (x.center - c_.ma.pivot_body).dot(ka) + x.radius * sa + left_a_ * rho_xc * sa;
    m += c_.ma.omega * std::min((rho_xc + x.radius) * sa, near_a);
    const Vec3 kb = (rel.rotation.transpose() * l).cross(c_.mb.spin_body);
    const double sb = kb.norm();
    const double near_b = -(y.center - c_.mb.pivot_body).dot(kb) + y.radius * sb + left_b_ * rho_yc * sb;
    m += c_.mb.omega * std::min((rho_yc + y.radius) * sb, near_b);
    return m;
  }

  // Triangle i of A against triangle j of B (tj: mapped into A's frame). Pairs whose bound reaches
  // `threshold` may return early with dt = threshold.
  LeafStep leaf(int i, int j, const Triangle& tj, double threshold) const {
    LeafStep s;
    const Triangle& ti = c_.a.triangles()[static_cast<size_t>(i)];
    const double rho_a = triangle_rho(c_.ma, ti);
    const double rho_b = triangle_rho(c_.mb, c_.b.triangles()[static_cast<size_t>(j)]);
    {  // cheap skip: the separation along one triangle's plane normal bounds the time as well
      Vec3 n;
      const double lb = triangle_plane_bound(ti, tj, &n);
      if (lb - c_.gap > c_.tol) {
        const double m = mu(rot_a_ * n, rho_a, rho_b);
        if (!(m > 0.0)) return s;
        const double dt = (lb - c_.gap) / m;
        if (dt >= threshold) {
          s.dt = dt;
          return s;
        }
      }
    }
    const double d = triangle_distance(ti, tj, &s.pa, &s.pb);
    s.d = d;
    if (d - c_.gap <= c_.tol) {
      s.contact = true;
      return s;
    }
    const double m = mu(rot_a_ * ((s.pb - s.pa) / d), rho_a, rho_b);  // world, A -> B
    if (m > 0.0) s.dt = (d - c_.gap) / m;
    return s;
  }

  // Lower bound on the time any triangle pair of nodes (ia, ib) needs to reach the gap: the largest of
  // the isotropic bound and the directional bounds along the best separating axis and the centre line
  // (each valid: the separation along a fixed direction L shrinks at most at rate
  // (T_A − T_B)·L + ω_A·ρ_A·|u_A × L| + ω_B·ρ_B·|u_B × L|, ρ over the node's sphere). *lb_out: the
  // lower bound on the nodes' distance (mm).
  double key(int ia, int ib, double* lb_out) const {
    const BvhNode& x = na_[static_cast<size_t>(ia)];
    const BvhNode& y = nb_[static_cast<size_t>(ib)];
    return key_of(x, y, detail::node_separations_f(x, y, frame_, std::max(c_.gap, 0.0)), lb_out);
  }

  // key() of two node pairs at once (their separations in one 8-lane pass where wide_).
  void keys(const int ia[2], const int ib[2], double key_out[2], double lb_out[2]) const {
    if (!wide_) {
      for (int k = 0; k < 2; ++k) key_out[k] = key(ia[k], ib[k], &lb_out[k]);
      return;
    }
    const BvhNode* x[2] = {&na_[static_cast<size_t>(ia[0])], &na_[static_cast<size_t>(ia[1])]};
    const BvhNode* y[2] = {&nb_[static_cast<size_t>(ib[0])], &nb_[static_cast<size_t>(ib[1])]};
    const std::array<detail::NodeSeparations, 2> sep =
        detail::node_separations2(*x[0], *y[0], *x[1], *y[1], frame_, std::max(c_.gap, 0.0));
    for (size_t k = 0; k < 2; ++k) key_out[k] = key_of(*x[k], *y[k], sep[k], &lb_out[k]);
  }

  double key_of(const BvhNode& x, const BvhNode& y, const detail::NodeSeparations& sep,
                double* lb_out) const {
    const double rho_xc = c_.ma.rho(x.center), rho_yc = c_.mb.rho(y.center);
    const double rho_a = rho_xc + x.radius;
    const double rho_b = rho_yc + y.radius;
    const double lb = std::max(sep.line, sep.box);
    *lb_out = lb;
    if (lb - c_.gap <= 0.0) return 0.0;
    auto directional = [&](const Vec3& l_body, double along) {
      const double m = mu_nodes(l_body, x, y, rho_xc, rho_yc);
      return m > 0.0 ? (along - c_.gap) / m : kInf;
    };
    const double mu_iso =
        c_.ma.translation_norm + c_.ma.omega * rho_a + c_.mb.translation_norm + c_.mb.omega * rho_b;
    double k = mu_iso > 0.0 ? (lb - c_.gap) / mu_iso : kInf;
    if (sep.box - c_.gap > 0.0) k = std::max(k, directional(sep.box_dir, sep.box));
    if (sep.line - c_.gap > 0.0) k = std::max(k, directional(sep.line_dir, sep.line));
    return k;
  }

 private:
  const Context& c_;
  Vec3 dtrans_;
  std::span<const BvhNode> na_, nb_;
  bool wide_ = c_.wide;
  Eigen::Matrix3d rot_a_ = Eigen::Matrix3d::Identity();
  double left_a_ = 0.0, left_b_ = 0.0;  // angle (rad) each body still turns until t = 1
};

// One advancement step at the poses pose_a, pose_b; pairs whose bound reaches `horizon` are ignored.
Step advance(const Context& c, const Pose& pose_a, const Pose& pose_b, double t, double horizon,
             const DistanceCache* cache) {
  Evaluator ev(c);
  ev.at(pose_a, pose_b, t);
  const auto na = c.a.nodes();
  const auto nb = c.b.nodes();
  const auto ta = c.a.triangles();
  const auto tb = c.b.triangles();
  Step s;
  s.dt = horizon;
  auto leaf_pair = [&](int i, int j, const Triangle& tj) {
    const LeafStep l = ev.leaf(i, j, tj, s.dt);
    if (l.contact) {
      s.contact = true;
      s.d = l.d;
      s.pair_a = i;
      s.pair_b = j;
      s.pa = l.pa;
      s.pb = l.pb;
    } else if (l.dt < s.dt) {
      s.dt = l.dt;
      s.pair_a = i;
      s.pair_b = j;
    }
  };

  if (cache && cache->tri_a >= 0 && cache->tri_b >= 0 && cache->tri_a < static_cast<int>(ta.size()) &&
      cache->tri_b < static_cast<int>(tb.size())) {
    leaf_pair(cache->tri_a, cache->tri_b,
              detail::map_triangle(ev.rel, tb[static_cast<size_t>(cache->tri_b)]));
    if (s.contact) return s;
  }

  TraversalStack<Entry> stack;
  Entry root{0, 0, 0.0, 0.0};
  root.key = ev.key(0, 0, &root.lb);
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
        const Triangle tj = detail::map_triangle(ev.rel, tb[static_cast<size_t>(j)]);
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
    {
      const int ia[2] = {c0.a, c1.a}, ib[2] = {c0.b, c1.b};
      double key[2], lb[2];
      ev.keys(ia, ib, key, lb);
      c0.key = key[0], c0.lb = lb[0], c1.key = key[1], c1.lb = lb[1];
    }
    if (c0.key > c1.key) std::swap(c0, c1);
    if (c1.key < s.dt) stack.push(c1);
    if (c0.key < s.dt) stack.push(c0);
  }
  return s;
}

// Fills the result for a stop at time t (poses pa, pb): a contact of triangles (ia, ib) with closest
// points qa, qb (A frame) at distance d, or, without contact, where it gave up (still before any).
void finish(const Context& c, const Pose& pa, const Pose& pb, double t, bool contact, double d, int ia,
            int ib, const Vec3& qa, const Vec3& qb, ContactResult* r) {
  r->hit = true;
  r->toi = t;
  r->at_start = contact && t == 0.0;
  r->converged = contact;
  if (contact) {
    r->distance = d;
    r->point_a = pa.apply(qa);
    r->point_b = pa.apply(qb);
    const Vec3 v = r->point_b - r->point_a;
    if (v.norm() > 0.0) {
      r->normal = v.normalized();
    } else {
      const Triangle& tri = c.a.triangles()[static_cast<size_t>(ia)];
      r->normal = (pa.rotation * (tri[1] - tri[0]).cross(tri[2] - tri[0])).normalized();
    }
    r->face_a = c.a.face_id(ia);
    r->face_b = c.b.face_id(ib);
  } else {
    const DistanceResult dr =
        distance(c.a, pa, c.b, pb, {.lanes = c.wide ? NodeBoundLanes::kWidest : NodeBoundLanes::kFour});
    r->distance = dr.distance;
    r->point_a = dr.point_a;
    r->point_b = dr.point_b;
    r->normal = dr.distance > 0.0 ? Vec3((dr.point_b - dr.point_a) / dr.distance) : Vec3::Zero();
    r->face_a = dr.face_a;
    r->face_b = dr.face_b;
  }
}

// Conservative advancement from time t0 (no contact before t0): one full traversal per step.
ContactResult advancement(const Context& c, const MovingBody& a, const MovingBody& b,
                          const ContactQuery& query, double t0, DistanceCache* cache, int iterations_before) {
  ContactResult r;
  double t = t0;
  for (int it = 0;; ++it) {
    const Pose pa = pose_at(a.motion, a.start, t);
    const Pose pb = pose_at(b.motion, b.start, t);
    const double horizon = 1.0 - t;
    const Step s = advance(c, pa, pb, t, horizon, cache);
    r.iterations = iterations_before + it + 1;
    if (s.pair_a >= 0) *cache = {s.pair_a, s.pair_b};
    if (s.contact || it + 1 >= query.max_iterations) {
      finish(c, pa, pb, t, s.contact, s.contact ? s.d : 0.0, s.pair_a, s.pair_b, s.pa, s.pb, &r);
      return r;
    }
    if (s.dt >= horizon) return r;  // no pair can reach the gap before t = 1
    // Advance by the safe step (a hair less, against rounding in the bound).
    t += s.dt * (1.0 - 1e-12);
  }
}

// Event queue over node pairs in time (see time_of_contact.hpp, ContactMethod::kEventQueue). Each
// entry holds an absolute time before which no triangle pair under it can reach the gap; the earliest
// is taken, re-evaluated at its time, and pushed back later, split into its children, or, for a
// triangle pair within gap + tolerance, reported as the contact: every other pair is still safe then.
struct Event {
  double t;  // no triangle pair under (a, b) reaches the gap before t
  int a, b;
  bool far;  // the node pair was farther apart than its size when pushed: re-evaluate before splitting
};

constexpr int kEventCapacity = 4096;
// An internal pair whose time is at most this much after the time of the current poses is split at
// those poses, earlier than its own time: its children's bounds stay valid from there, and a child
// never gets a time before its parent's, which covers them already. Saves recomputing the poses
// (measured: 1.03-1.19x faster on all 9 benchmark cases at 0.005, ~250 -> ~50-120 pose updates per
// query; 0.01 was mixed). Leaf pairs and re-evaluations of far pairs use the exact time of their
// event (a contact is found at its time, and each re-evaluation makes progress).
constexpr double kPoseReuse = 0.005;

// The queue; full() leaves room for one split.
class EventHeap : public FixedHeap<Event, &Event::t, kEventCapacity> {
 public:
  bool full() const noexcept { return size() + 2 > kEventCapacity; }
};

ContactResult event_queue(const Context& c, const MovingBody& a, const MovingBody& b,
                          const ContactQuery& query, DistanceCache* cache) {
  const auto na = c.a.nodes();
  const auto nb = c.b.nodes();
  const auto tb = c.b.triangles();
  const long max_events = 256L * std::max(query.max_iterations, 1);
  ContactResult r;
  EventHeap heap;
  heap.push({0.0, 0, 0, false});
  double tc = -1.0;  // time of the poses below
  Pose pa, pb;
  Evaluator ev(c);
  long events = 0;
  auto push = [&](const Event& e) {
    if (e.t < 1.0) heap.push(e);
  };
  while (!heap.empty()) {
    const Event e = heap.pop();
    ++events;
    const bool exact = e.far || (na[static_cast<size_t>(e.a)].leaf() && nb[static_cast<size_t>(e.b)].leaf());
    if (e.t != tc && (exact || e.t - tc > kPoseReuse)) {
      tc = e.t;
      pa = pose_at(a.motion, a.start, tc);
      pb = pose_at(b.motion, b.start, tc);
      ev.at(pa, pb, tc);
    }
    r.iterations = static_cast<int>(std::min<long>(events, std::numeric_limits<int>::max()));
    if (heap.full() || events >= max_events) {
      // Out of room (or of budget): go on by plain advancement from here (nothing touches before tc).
      if (events >= max_events) {
        finish(c, pa, pb, tc, false, 0.0, -1, -1, Vec3::Zero(), Vec3::Zero(), &r);
        return r;
      }
      return advancement(c, a, b, query, tc, cache, r.iterations);
    }
    const BvhNode& x = na[static_cast<size_t>(e.a)];
    const BvhNode& y = nb[static_cast<size_t>(e.b)];
    if (x.leaf() && y.leaf()) {
      const Triangle tj = detail::map_triangle(ev.rel, tb[static_cast<size_t>(y.first)]);
      const LeafStep ls = ev.leaf(x.first, y.first, tj, kInf);
      if (ls.contact) {
        *cache = {x.first, y.first};
        finish(c, pa, pb, tc, true, ls.d, x.first, y.first, ls.pa, ls.pb, &r);
        return r;
      }
      if (ls.dt < kInf) push({tc + ls.dt, e.a, e.b, false});
      continue;
    }
    if (e.far) {
      double lb;
      const double key = ev.key(e.a, e.b, &lb);
      if (lb - c.gap > kFrontierRatio * (x.radius + y.radius)) {
        if (key < kInf) push({std::max(e.t, tc + key), e.a, e.b, true});
        continue;
      }
    }
    int c0a, c0b, c1a, c1b;
    if (!x.leaf() && (y.leaf() || x.radius >= y.radius)) {
      c0a = x.first, c1a = x.first + 1, c0b = c1b = e.b;
    } else {
      c0a = c1a = e.a, c0b = y.first, c1b = y.first + 1;
    }
    const int ia[2] = {c0a, c1a}, ib[2] = {c0b, c1b};
    double key[2], lb[2];
    ev.keys(ia, ib, key, lb);
    for (int k = 0; k < 2; ++k) {
      if (!(key[k] < kInf)) continue;
      const bool far = lb[k] - c.gap > kFrontierRatio * (na[static_cast<size_t>(ia[k])].radius +
                                                         nb[static_cast<size_t>(ib[k])].radius);
      push({std::max(e.t, tc + key[k]), ia[k], ib[k], far});
    }
  }
  return r;  // no pair reaches the gap before t = 1
}

}  // namespace

ContactResult time_of_contact(const MovingBody& a, const MovingBody& b, const ContactQuery& query) {
  Context c{*a.bvh,
            *b.bvh,
            motion_bound(a.motion, a.start),
            motion_bound(b.motion, b.start),
            query.gap,
            std::max(query.tolerance, 0.0),
            query.lanes == NodeBoundLanes::kWidest && detail::wide_node_bound()};
  DistanceCache local;
  DistanceCache* cache = query.cache ? query.cache : &local;
  if (query.method == ContactMethod::kAdvancement) return advancement(c, a, b, query, 0.0, cache, 0);
  return event_queue(c, a, b, query, cache);
}

}  // namespace orthoset
