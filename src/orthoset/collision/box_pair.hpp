// Lower bounds on the distance between two hierarchy nodes of two bodies (internal to collision/).
// The node of body B is mapped into body A's frame by `rel` (B body -> A body).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define ORTHOSET_NODE_BOUND_SSE 1
#endif

#include "orthoset/collision/bvh.hpp"
#include "orthoset/collision/rigid_motion.hpp"

namespace orthoset::detail {

/// Sphere bound: |c_a − c_b| − r_a − r_b (mm; negative when the spheres overlap).
inline double sphere_separation(const BvhNode& a, const BvhNode& b, const Pose& rel) {
  return (rel.apply(b.center) - a.center).norm() - a.radius - b.radius;
}

namespace box {
// Edge axis L = e_i × r.col(j) (A's box axis i crossed with B's box axis j, in A's box frame):
// *len2 = |L|², *p = t·L and the return value |t·L| − (A's and B's box radii along L), all unnormalised.
inline double edge_axis(const Eigen::Matrix3d& r, const Eigen::Matrix3d& ar, const Vec3& t, const Vec3& ha,
                        const Vec3& hb, int i, int j, double* len2, double* p) {
  const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
  const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
  *len2 = r(i1, j) * r(i1, j) + r(i2, j) * r(i2, j);
  *p = t[i2] * r(i1, j) - t[i1] * r(i2, j);
  const double ra = ha[i1] * ar(i2, j) + ha[i2] * ar(i1, j);
  const double rb = hb[j1] * ar(i, j2) + hb[j2] * ar(i, j1);
  return std::abs(*p) - ra - rb;
}

// The 15-axis test. r: B's box axes in A's box frame (A^T R B), t: B's box centre in A's box frame;
// the result starts at `floor` (a bound already known, e.g. the sphere's) and returns as soon as one
// axis reaches `enough`.
inline double separation_in_frame(const Eigen::Matrix3d& r, const Vec3& t, const Vec3& ha, const Vec3& hb,
                                  double enough, double floor) {
  constexpr double kEps = 1e-9;
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += kEps;
  double best = floor;
  for (int i = 0; i < 3; ++i) {
    const double s = std::abs(t[i]) - ha[i] - hb.dot(ar.row(i));
    if (s >= enough) return s;
    best = std::max(best, s);
  }
  for (int j = 0; j < 3; ++j) {
    const double s = std::abs(t.dot(r.col(j))) - ha.dot(ar.col(j)) - hb[j];
    if (s >= enough) return s;
    best = std::max(best, s);
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double len2, p;
      const double num = edge_axis(r, ar, t, ha, hb, i, j, &len2, &p);
      if (len2 < 1e-12) continue;
      const double s = num / std::sqrt(len2);
      if (s >= enough) return s;
      best = std::max(best, s);
    }
  }
  return best;
}
}  // namespace box

/// Largest separation of the two oriented boxes along the 15 separating-axis candidates, each
/// normalised: a lower bound on their Euclidean distance (mm), ≤ 0 when they overlap. Returns as soon
/// as one axis separates them by at least `enough`.
inline double box_separation(const BvhNode& a, const BvhNode& b, const Pose& rel, double enough) {
  const Eigen::Matrix3d r = a.axes.transpose() * (rel.rotation * b.axes);
  const Vec3 t = a.axes.transpose() * (rel.apply(b.center) - a.center);
  return box::separation_in_frame(r, t, a.half, b.half, enough, -std::numeric_limits<double>::infinity());
}

/// The separations of two nodes the time of contact uses, with their directions (unit, body A's
/// frame, from A towards B).
struct NodeSeparations {
  double line = -std::numeric_limits<double>::infinity();  ///< mm: sphere bound and boxes' separation
                                                           ///< along the centre line (the larger)
  Vec3 line_dir = Vec3::UnitX();                           ///< the centre line
  double box = -std::numeric_limits<double>::infinity();   ///< mm: largest of the box axes tried, only
                                                           ///< when above `floor` (else -inf)
  Vec3 box_dir = Vec3::UnitX();                            ///< that axis
};

/// One pass (B's box mapped into A's box frame once): the sphere bound, the centre-line axis (the
/// candidate the 15 axes miss when the boxes lie diagonally from each other) and the box axes, of
/// which only a separation above `floor` (≥ 0) is kept. The 9 edge axes are tried only when neither
/// the 6 face axes nor the centre line separate the nodes by more than `floor` (measured on the time
/// of contact: 1.1-1.35x faster on all 9 benchmark cases, with 5-15% more events); an edge axis takes
/// its square root only when it beats the best so far (compared squared, sound because only values
/// above floor ≥ 0 matter).
inline NodeSeparations node_separations(const BvhNode& a, const BvhNode& b, const Pose& rel, double floor) {
  constexpr double kEps = 1e-9;
  NodeSeparations out;
  const Vec3 dc = rel.apply(b.center) - a.center;
  const double dn = dc.norm();
  const Eigen::Matrix3d r = a.axes.transpose() * (rel.rotation * b.axes);
  const Vec3 t = a.axes.transpose() * dc;
  Eigen::Matrix3d ar = r.cwiseAbs();
  ar.array() += kEps;
  out.line = dn - a.radius - b.radius;
  if (dn > 0.0) {
    out.line_dir = dc / dn;
    const Vec3 la = t / dn;
    const Vec3 lb = r.transpose() * la;
    out.line = std::max(out.line, std::max(dn - a.half.dot(la.cwiseAbs()) - b.half.dot(lb.cwiseAbs()), 0.0));
  }
  const Vec3& ha = a.half;
  const Vec3& hb = b.half;
  double best = std::max(floor, 0.0);
  Vec3 axis = Vec3::Zero();  // in A's box frame; zero: nothing above floor
  for (int i = 0; i < 3; ++i) {
    const double s = std::abs(t[i]) - ha[i] - hb.dot(ar.row(i));
    if (s > best) {
      best = s;
      axis = Vec3::Unit(i) * (t[i] >= 0.0 ? 1.0 : -1.0);
    }
  }
  for (int j = 0; j < 3; ++j) {
    const double p = t.dot(r.col(j));
    const double s = std::abs(p) - ha.dot(ar.col(j)) - hb[j];
    if (s > best) {
      best = s;
      axis = r.col(j) * (p >= 0.0 ? 1.0 : -1.0);
    }
  }
  const bool edges = axis == Vec3::Zero() && !(out.line > floor);  // nothing separates yet
  for (int i = 0; i < (edges ? 3 : 0); ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      double len2, p;
      const double num = box::edge_axis(r, ar, t, ha, hb, i, j, &len2, &p);
      if (len2 < 1e-12) continue;
      // num / len > best ≥ 0 needs num > 0 and num² > best²·len²
      if (num <= 0.0 || num * num <= best * best * len2) continue;
      const double len = std::sqrt(len2);
      best = num / len;
      // L = e_i x r.col(j): components i1 = -r(i2, j), i2 = r(i1, j).
      axis = Vec3::Zero();
      axis[i1] = -r(i2, j);
      axis[i2] = r(i1, j);
      axis *= (p >= 0.0 ? 1.0 : -1.0) / len;
    }
  }
  if (axis != Vec3::Zero()) {
    out.box = best;
    out.box_dir = a.axes * axis;
  }
  return out;
}

/// Lower bound (mm, ≥ 0 when separated): the sphere bound, the centre-line axis and the 15 axes of
/// box_separation; stops early once it reaches `enough`.
/// One pass: the sphere bound first (one mapped centre), then B's box in A's box frame (A^T R B and
/// the centre, computed once), from which the centre-line axis costs one more 3x3 product (its
/// directions in both box frames are t / |t| and r^T t / |t|), then the 15 axes.
inline double node_lower_bound(const BvhNode& a, const BvhNode& b, const Pose& rel, double enough) {
  const Vec3 dc = rel.apply(b.center) - a.center;
  const double dn = dc.norm();
  const double sphere = dn - a.radius - b.radius;
  if (sphere >= enough) return sphere;
  const Eigen::Matrix3d r = a.axes.transpose() * (rel.rotation * b.axes);
  const Vec3 t = a.axes.transpose() * dc;
  double s = sphere;
  if (dn > 0.0) {
    const Vec3 la = t / dn;
    const Vec3 lb = r.transpose() * la;
    s = std::max(s, dn - a.half.dot(la.cwiseAbs()) - b.half.dot(lb.cwiseAbs()));
    if (s >= enough) return s;
  }
  return box::separation_in_frame(r, t, a.half, b.half, enough, s);
}

/// The node bound of node_lower_bound in single precision, 4 lanes wide with SSE (x86-64 baseline,
/// no -march flag; other targets fall back to node_lower_bound). `NodeBoundFrame` holds the
/// per-query data (the relative pose and its rotation's entries as broadcast float vectors).
///
/// Same candidates as node_lower_bound: the sphere bound (double), the centre line and the 15 box
/// axes (float). Rows of B's axes are rotated by R (M = R·B, rows), then r = Aᵀ·M (rows, vectors over
/// B's axes), its columns by one 4×4 transpose; t = Aᵀ·dc with dc = R·c_b + T − c_a in double (the
/// cancellation of the large body-frame coordinates happens in double, so every float quantity is
/// at most S = |dc| + Σ ha + Σ hb in size).
///
/// Margin (why the float value is still a lower bound of the exact one): u = 2⁻²⁴. Inputs rounded to
/// float err by ≤ u relative; the axes and R are orthonormal, so every entry of M and r is a 3-term
/// dot of numbers ≤ 1 with unit row/column norms: |Δr_ij| ≤ 16u (3u rounding per product stage, u
/// input rounding, the first stage's error summed over a unit column). |Δt_i| ≤ 6u·|dc|. Each
/// axis numerator N = |t·L| − Σ ha|a·L| − Σ hb|b·L| is then wrong by ≤ ΔN: face axes of A ≤ 26u·S,
/// face axes of B ≤ 70u·S (p_j = Σ t_i r_ij carries √3·16u·|dc|), centre line ≤ 50u·S, edge axes
/// ≤ 50u·S (two products of r and t, the radii two terms each). The value N/|L| also moves by
/// |N/|L||·Δ|L|/|L̃| ≤ S·Δ|L|/|L̃| when |L| (1 for the face axes, √(r²+r²) for the edges) is computed
/// as |L̃|, Δ|L| ≤ 28u; so (Ñ − ΔN − S·Δ|L|)/|L̃| ≤ N/|L|. The code subtracts kMargin·S with
/// kMargin = 128u (≥ 98u + the sqrt/division rounding) from every float numerator before the
/// division: 7.6e-6·S, e.g. 8e-6 mm on leaf pairs of 1 mm, 2e-4 mm at the root of two molars. A
/// degenerate edge axis (|L| → 0) has N ≤ |t|·|L| → 0, so its Ñ − margin is negative: harmless.
struct NodeBoundFrame {
  const Pose& rel;
#ifdef ORTHOSET_NODE_BOUND_SSE
  __m128 rot[3][3];  // rot[i][k] = R(i, k) in all lanes
#endif
  std::array<float, 9> rot_f{};  // R(i, k) at 3·i + k (for the 8-lane bound's broadcasts)
  explicit NodeBoundFrame(const Pose& pose) : rel(pose) {
    refresh();
  }
  /// Re-reads the pose (after it changed).
  void refresh() {
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        rot_f[static_cast<size_t>(3 * i + k)] = static_cast<float>(rel.rotation(i, k));
#ifdef ORTHOSET_NODE_BOUND_SSE
        rot[i][k] = _mm_set1_ps(rot_f[static_cast<size_t>(3 * i + k)]);
#endif
      }
  }
};

inline constexpr double kNodeBoundMargin = 128.0 / 16777216.0;  // 128·2⁻²⁴ (see NodeBoundFrame)

#ifdef ORTHOSET_NODE_BOUND_SSE
namespace sse {
template <int I>
inline __m128 lane(__m128 v) {
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(I, I, I, I));
}
inline __m128 abs(__m128 v) {
  return _mm_andnot_ps(_mm_set1_ps(-0.0f), v);
}
inline float hmax(__m128 v) {
  v = _mm_max_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 0, 3, 2)));
  v = _mm_max_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtss_f32(v);
}
inline float hsum3(__m128 v) {  // lanes 0-2
  const __m128 s = _mm_add_ps(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 3, 3, 1)));
  return _mm_cvtss_f32(_mm_add_ss(s, _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 3, 3, 2))));
}
// Lanes (1, 2, 0) and (2, 0, 1) of lanes 0-2 (i + 1 and i + 2 mod 3); lane 3 kept.
inline __m128 next1(__m128 v) {
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 0, 2, 1));
}
inline __m128 next2(__m128 v) {
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 1, 0, 2));
}
}  // namespace sse
#endif

#ifdef ORTHOSET_NODE_BOUND_SSE
namespace sse {
// M = R·B by rows (m[i][j] = (R·B)(i, j); lane 3 is 0): shared by every node of A paired with b.
inline void rotated_rows(const NodeBoundFrame& f, const BvhNode& b, __m128 m[3]) {
  const __m128 b0 = _mm_loadu_ps(b.axes_rows_f[0].data());
  const __m128 b1 = _mm_loadu_ps(b.axes_rows_f[1].data());
  const __m128 b2 = _mm_loadu_ps(b.axes_rows_f[2].data());
  for (int i = 0; i < 3; ++i)
    m[i] = _mm_add_ps(_mm_add_ps(_mm_mul_ps(f.rot[i][0], b0), _mm_mul_ps(f.rot[i][1], b1)),
                      _mm_mul_ps(f.rot[i][2], b2));
}

// One node pair after the sphere: B's box in A's box frame (r = Aᵀ·M by rows, t = Aᵀ·dc) and the
// candidates in three stages (centre line, 6 face axes, 9 edge axes), each a lower bound.
struct BoxPairF {
  __m128 r0, r1, r2, t, ha, hb, margin;
  double dn, margin_d;

  BoxPairF(const BvhNode& a, const BvhNode& b, const __m128 m[3], const Vec3& dc, double dist) : dn(dist) {
    ha = _mm_loadu_ps(a.half_f.data());
    hb = _mm_loadu_ps(b.half_f.data());
    margin_d = kNodeBoundMargin * (dn + a.half.sum() + b.half.sum());
    margin = _mm_set1_ps(static_cast<float>(margin_d));
    const __m128 a0 = _mm_loadu_ps(a.axes_rows_f[0].data());
    const __m128 a1 = _mm_loadu_ps(a.axes_rows_f[1].data());
    const __m128 a2 = _mm_loadu_ps(a.axes_rows_f[2].data());
    r0 = row(lane<0>(a0), lane<0>(a1), lane<0>(a2), m);
    r1 = row(lane<1>(a0), lane<1>(a1), lane<1>(a2), m);
    r2 = row(lane<2>(a0), lane<2>(a1), lane<2>(a2), m);
    t = _mm_add_ps(_mm_add_ps(_mm_mul_ps(a0, _mm_set1_ps(static_cast<float>(dc[0]))),
                              _mm_mul_ps(a1, _mm_set1_ps(static_cast<float>(dc[1])))),
                   _mm_mul_ps(a2, _mm_set1_ps(static_cast<float>(dc[2]))));
  }
  static __m128 row(__m128 c0, __m128 c1, __m128 c2, const __m128 m[3]) {  // Σ_k A(k, i)·M.row(k)
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(c0, m[0]), _mm_mul_ps(c1, m[1])), _mm_mul_ps(c2, m[2]));
  }
  // p_j = t·r.col(j) (B's face axes, lanes j).
  __m128 p() const {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(lane<0>(t), r0), _mm_mul_ps(lane<1>(t), r1)),
                      _mm_mul_ps(lane<2>(t), r2));
  }
  // The centre line: dn − (ha·|t| + hb·|p|) / dn (−inf when the centres coincide).
  double line(__m128 ap) const {
    if (!(dn > 0.0)) return -std::numeric_limits<double>::infinity();
    const float proj = hsum3(_mm_add_ps(_mm_mul_ps(ha, abs(t)), _mm_mul_ps(hb, ap)));
    return dn - static_cast<double>(proj) / dn - margin_d;
  }
  // The 6 face axes.
  double faces(__m128 ap) const {
    __m128 face_a, face_b;
    face_lanes(ap, &face_a, &face_b);
    return static_cast<double>(hmax(_mm_max_ps(face_a, face_b)));
  }
  // The 6 face axes by lanes: A's axes i (lanes i), B's axes j (lanes j); lane 3 −inf.
  void face_lanes(__m128 ap, __m128* out_a, __m128* out_b) const {
    const __m128 ar0 = abs(r0), ar1 = abs(r1), ar2 = abs(r2);
    const __m128 ra_b = _mm_add_ps(_mm_add_ps(_mm_mul_ps(lane<0>(ha), ar0), _mm_mul_ps(lane<1>(ha), ar1)),
                                   _mm_mul_ps(lane<2>(ha), ar2));
    const __m128 face_b = _mm_sub_ps(_mm_sub_ps(_mm_sub_ps(ap, ra_b), hb), margin);
    __m128 c0 = r0, c1 = r1, c2 = r2, c3 = _mm_setzero_ps();  // columns of r (lanes i)
    _MM_TRANSPOSE4_PS(c0, c1, c2, c3);
    const __m128 rb_a =
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(lane<0>(hb), abs(c0)), _mm_mul_ps(lane<1>(hb), abs(c1))),
                   _mm_mul_ps(lane<2>(hb), abs(c2)));
    const __m128 face_a = _mm_sub_ps(_mm_sub_ps(_mm_sub_ps(abs(t), ha), rb_a), margin);
    // Lane 3 of both is −margin; made −inf, so that overlapping nodes keep their (negative) overlap
    // as the bound: the dive follows the child of deeper overlap (with 0 there, ties: +17% node
    // tests on antagonists-20k).
    const __m128 lane3_off = _mm_setr_ps(0.0f, 0.0f, 0.0f, -std::numeric_limits<float>::infinity());
    *out_a = _mm_add_ps(face_a, lane3_off);
    *out_b = _mm_add_ps(face_b, lane3_off);
  }
  // The 9 edge axes L = e_i × r.col(j) (lanes i): |L|² = r(i1, j)² + r(i2, j)², t·L = t_i2·r(i1, j) −
  // t_i1·r(i2, j), radii ha_i1·|r(i2, j)| + ha_i2·|r(i1, j)| and hb_j1·|r(i, j2)| + hb_j2·|r(i, j1)|.
  double edges() const {
    __m128 e[3];
    edge_lanes(e);
    return static_cast<double>(hmax(_mm_max_ps(_mm_max_ps(e[0], e[1]), e[2])));
  }
  // e[j][i]: the edge axis e_i × r.col(j); lane 3 −inf.
  void edge_lanes(__m128 e[3]) const {
    __m128 c0 = r0, c1 = r1, c2 = r2, c3 = _mm_setzero_ps();
    _MM_TRANSPOSE4_PS(c0, c1, c2, c3);
    const __m128 ac0 = abs(c0), ac1 = abs(c1), ac2 = abs(c2);
    const __m128 hb0 = lane<0>(hb), hb1 = lane<1>(hb), hb2 = lane<2>(hb);
    e[0] = edge(c0, ac1, ac2, hb1, hb2);
    e[1] = edge(c1, ac2, ac0, hb2, hb0);
    e[2] = edge(c2, ac0, ac1, hb0, hb1);
  }
  __m128 edge(__m128 c, __m128 acj1, __m128 acj2, __m128 hbj1, __m128 hbj2) const {
    const __m128 tiny = _mm_set1_ps(1e-12f);
    const __m128 x1 = next1(c), x2 = next2(c);  // r(i1, j), r(i2, j)
    const __m128 len2 = _mm_add_ps(_mm_mul_ps(x1, x1), _mm_mul_ps(x2, x2));
    const __m128 tl = abs(_mm_sub_ps(_mm_mul_ps(next2(t), x1), _mm_mul_ps(next1(t), x2)));
    const __m128 ra = _mm_add_ps(_mm_mul_ps(next1(ha), abs(x2)), _mm_mul_ps(next2(ha), abs(x1)));
    const __m128 rb = _mm_add_ps(_mm_mul_ps(hbj1, acj2), _mm_mul_ps(hbj2, acj1));
    const __m128 num = _mm_sub_ps(_mm_sub_ps(_mm_sub_ps(tl, ra), rb), margin);
    const __m128 ok = _mm_cmpgt_ps(len2, tiny);
    const __m128 v = _mm_div_ps(num, _mm_sqrt_ps(_mm_max_ps(len2, tiny)));
    return _mm_or_ps(_mm_and_ps(ok, v),
                     _mm_andnot_ps(ok, _mm_set1_ps(-std::numeric_limits<float>::infinity())));
  }
};
}  // namespace sse
#endif

/// node_lower_bound in float (see NodeBoundFrame): a lower bound of the nodes' distance (mm) that is
/// at most kNodeBoundMargin·S (plus the edge axes' 1/|L| of it) below the double one; stops early
/// once it reaches `enough`.
inline double node_lower_bound_f(const BvhNode& a, const BvhNode& b, const NodeBoundFrame& f, double enough) {
#ifndef ORTHOSET_NODE_BOUND_SSE
  return node_lower_bound(a, b, f.rel, enough);
#else
  const Vec3 dc = f.rel.apply(b.center) - a.center;
  const double dn = dc.norm();
  double s = dn - a.radius - b.radius;
  if (s >= enough) return s;
  __m128 m[3];
  sse::rotated_rows(f, b, m);
  const sse::BoxPairF box(a, b, m, dc, dn);
  const __m128 ap = sse::abs(box.p());
  s = std::max(s, box.line(ap));
  if (s >= enough) return s;
  s = std::max(s, box.faces(ap));
  if (s >= enough) return s;
  return std::max(s, box.edges());
#endif
}

/// The support line (round 10): along the centre line u = dc / |dc| (dc = B's mapped centre minus A's),
/// with the nodes' support points (BvhNode::hull_x, in their box frames) in place of their boxes:
/// |dc| − max_k (Aᵀu)·p_k − max_k (−BᵀRᵀu)·q_k − eps_a − eps_b (mm), a lower bound of the distance of
/// the nodes' triangles (−inf when the centres coincide). Double, from the float points. Where the
/// boxes are loose (curved crown patches) it is the tighter bound (docs/collision.md, round 10).
inline double support_line(const BvhNode& a, const BvhNode& b, const Pose& rel, const Vec3& dc, double dn) {
  if (!(dn > 0.0)) return -std::numeric_limits<double>::infinity();
  const Vec3 ua = a.axes.transpose() * dc / dn;
  const Vec3 ub = -(b.axes.transpose() * (rel.rotation.transpose() * dc)) / dn;
  double ha = -std::numeric_limits<double>::infinity(), hb = ha;
  for (size_t k = 0; k < static_cast<size_t>(kSupportPoints); ++k) {
    ha = std::max(ha, ua[0] * a.hull_x[k] + ua[1] * a.hull_y[k] + ua[2] * a.hull_z[k]);
    hb = std::max(hb, ub[0] * b.hull_x[k] + ub[1] * b.hull_y[k] + ub[2] * b.hull_z[k]);
  }
  return dn - ha - hb - static_cast<double>(a.hull_eps) - static_cast<double>(b.hull_eps);
}

/// The distance search's node bound in 4 lanes: node_lower_bound_f, then (below `enough`) the support line.
inline double distance_lower_bound_f(const BvhNode& a, const BvhNode& b, const NodeBoundFrame& f,
                                     double enough) {
  const double s = node_lower_bound_f(a, b, f, enough);
  if (s >= enough) return s;
  const Vec3 dc = f.rel.apply(b.center) - a.center;
  return std::max(s, support_line(a, b, f.rel, dc, dc.norm()));
}

/// Helpers of node_separations_f and node_separations2 (the float lanes to the result).
/// The centre line: the sphere bound and the float centre-line value `box_line` (clamped at 0).
inline void set_line(NodeSeparations* out, const BvhNode& a, const BvhNode& b, const Vec3& dc, double dn,
                     double box_line) {
  out->line = dn - a.radius - b.radius;
  if (dn > 0.0) {
    out->line_dir = dc / dn;
    out->line = std::max(out->line, std::max(box_line, 0.0));
  }
}
/// The box lane that separates most: kind 0: A's face axis li, 1: B's face axis li, 2: edge axis
/// (li / 3, li % 3); -1: none above the floor.
struct BoxLane {
  float v = 0.0f;
  int kind = -1, li = 0;
};
inline BoxLane best_face_lane(const float* face_a, const float* face_b, double floor) {
  BoxLane best;
  best.v = static_cast<float>(std::max(floor, 0.0));
  const float* lanes[2] = {face_a, face_b};
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3; ++i)
      if (lanes[k][i] > best.v) best = {lanes[k][i], k, i};
  return best;
}
/// The 9 edge axes are tried only when nothing separates the nodes above the floor yet.
inline bool needs_edges(const BoxLane& faces, const NodeSeparations& out, double floor) {
  return faces.kind < 0 && !(out.line > floor);
}
/// Edge lanes e_j[i] (the axis e_i x r.col(j)).
inline void best_edge_lane(const float* e0, const float* e1, const float* e2, BoxLane* best) {
  const float* e[3] = {e0, e1, e2};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      if (e[j][i] > best->v) *best = {e[j][i], 2, 3 * i + j};
}
/// The winning lane's axis rebuilt in double, oriented from A towards B.
inline void set_box(NodeSeparations* out, const BoxLane& best, const BvhNode& a, const BvhNode& b,
                    const Pose& rel, const Vec3& dc) {
  if (best.kind < 0) return;
  Vec3 axis;
  if (best.kind == 0) {
    axis = a.axes.col(best.li);
  } else if (best.kind == 1) {
    axis = rel.rotation * b.axes.col(best.li);
  } else {
    axis = a.axes.col(best.li / 3).cross(rel.rotation * b.axes.col(best.li % 3));
    axis.normalize();
  }
  out->box = static_cast<double>(best.v);
  out->box_dir = axis.dot(dc) >= 0.0 ? axis : Vec3(-axis);
}

/// node_separations with the float node bound (see NodeBoundFrame; frame of the same `rel`): each
/// separation is the float value (a lower bound of the exact one along the exact axis, as in
/// node_lower_bound_f), and the chosen axis is rebuilt in double from the lane that won (A's face
/// axis, R·B's face axis or their cross product, oriented from A towards B), so that the direction
/// is as exact as node_separations' and the separation along it is still a lower bound.
inline NodeSeparations node_separations_f(const BvhNode& a, const BvhNode& b, const NodeBoundFrame& f,
                                          double floor) {
#ifndef ORTHOSET_NODE_BOUND_SSE
  return node_separations(a, b, f.rel, floor);
#else
  NodeSeparations out;
  const Vec3 dc = f.rel.apply(b.center) - a.center;
  const double dn = dc.norm();
  __m128 m[3];
  sse::rotated_rows(f, b, m);
  const sse::BoxPairF box(a, b, m, dc, dn);
  const __m128 ap = sse::abs(box.p());
  set_line(&out, a, b, dc, dn, box.line(ap));
  alignas(16) float lanes[2][4];
  __m128 face_a, face_b;
  box.face_lanes(ap, &face_a, &face_b);
  _mm_store_ps(lanes[0], face_a);
  _mm_store_ps(lanes[1], face_b);
  BoxLane best = best_face_lane(lanes[0], lanes[1], floor);
  if (needs_edges(best, out, floor)) {
    __m128 e[3];
    box.edge_lanes(e);
    alignas(16) float edges[3][4];
    for (int j = 0; j < 3; ++j) _mm_store_ps(edges[j], e[j]);
    best_edge_lane(edges[0], edges[1], edges[2], &best);
  }
  set_box(&out, best, a, b, f.rel, dc);
  return out;
#endif
}

/// The 8-lane node bound (AVX2 + FMA, chosen at run time: the build has no -march): the float bound
/// of node_lower_bound_f for two node pairs at once, pair 0 in lanes 0-3 and pair 1 in lanes 4-7 (the
/// SSE code's lanes, twice), so that the two children of a split cost one pass
/// (box_pair_avx2.cpp). Same candidates and margin: an FMA rounds once where the SSE code rounds
/// twice, so NodeBoundFrame's derivation holds. A stage runs for both pairs while either is below
/// `enough`, and every stage is a lower bound, so each value is a lower bound of its pair's distance.
/// The centre-line stage takes the support line too (support_line, in float with the same margin:
/// the points' support sums against the boxes', one division): the value is distance_lower_bound_f's
/// up to rounding.
/// Needs wide_node_bound() (where it is false it computes the two distance_lower_bound_f).
std::array<double, 2> node_lower_bounds2(const BvhNode& a0, const BvhNode& b0, const BvhNode& a1,
                                         const BvhNode& b1, const NodeBoundFrame& f, double enough);

/// node_separations_f of two node pairs at once with the 8-lane code (as node_lower_bounds2; the
/// edge axes run for both when either needs them). Needs wide_node_bound() (else two node_separations_f).
std::array<NodeSeparations, 2> node_separations2(const BvhNode& a0, const BvhNode& b0, const BvhNode& a1,
                                                 const BvhNode& b1, const NodeBoundFrame& f, double floor);

/// What the overlap search needs of the two children of a split: whether each node pair is separated
/// (the float node bound of node_lower_bound_f is > 0) and its sphere bound (mm), the order in
/// which the search visits them.
struct OverlapKeys {
  std::array<bool, 2> separated{};
  std::array<double, 2> sphere{};
};

/// OverlapKeys with the 8-lane code (as node_lower_bounds2, with `enough` just above 0; the 9 edge axes
/// by the sign of their margin-lowered numerators, no square root or division: the value's sign is
/// all that is needed). Needs wide_node_bound() (else node_overlaps_f).
OverlapKeys node_overlaps2(const BvhNode& a0, const BvhNode& b0, const BvhNode& a1, const BvhNode& b1,
                           const NodeBoundFrame& f);

/// OverlapKeys with two calls of the 4-lane node_lower_bound_f.
inline OverlapKeys node_overlaps_f(const BvhNode& a0, const BvhNode& b0, const BvhNode& a1, const BvhNode& b1,
                                   const NodeBoundFrame& f) {
  constexpr double kAbove = std::numeric_limits<double>::min();
  return {{node_lower_bound_f(a0, b0, f, kAbove) > 0.0, node_lower_bound_f(a1, b1, f, kAbove) > 0.0},
          {sphere_separation(a0, b0, f.rel), sphere_separation(a1, b1, f.rel)}};
}

/// True when the CPU has AVX2 and FMA (checked once), so the 8-lane bounds can run.
bool wide_node_bound();

/// Triangle `t` of body B mapped into body A's frame.
inline Triangle map_triangle(const Pose& rel, const Triangle& t) {
  return {rel.apply(t[0]), rel.apply(t[1]), rel.apply(t[2])};
}

}  // namespace orthoset::detail
