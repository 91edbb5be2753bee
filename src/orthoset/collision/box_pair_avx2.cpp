// The 8-lane node bounds (box_pair.hpp: node_lower_bounds2, node_separations2): AVX2 + FMA, compiled
// for that target function by function (the build has no -march) and chosen at run time by
// wide_node_bound(). Two node pairs at once: pair 0 in lanes 0-3, pair 1 in lanes 4-7, each half the
// SSE code's four lanes (every shuffle below stays within its 128-bit half).
#include "orthoset/collision/box_pair.hpp"

#ifdef ORTHOSET_NODE_BOUND_SSE
#include <immintrin.h>
#define ORTHOSET_AVX2_FMA __attribute__((target("avx2,fma")))
#endif

namespace orthoset::detail {

namespace {
bool cpu_has_avx2_fma() {
#ifdef ORTHOSET_NODE_BOUND_SSE
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}
}  // namespace

bool wide_node_bound() {
  static const bool cpu = cpu_has_avx2_fma();
  return cpu;
}

#ifdef ORTHOSET_NODE_BOUND_SSE
namespace {
namespace avx {

constexpr float kNegInf = -std::numeric_limits<float>::infinity();

ORTHOSET_AVX2_FMA inline __m256 two(const std::array<float, 4>& lo, const std::array<float, 4>& hi) {
  return _mm256_set_m128(_mm_loadu_ps(hi.data()), _mm_loadu_ps(lo.data()));
}
ORTHOSET_AVX2_FMA inline __m256 halves(double lo, double hi) {  // lo in lanes 0-3, hi in 4-7
  return _mm256_set_m128(_mm_set1_ps(static_cast<float>(hi)), _mm_set1_ps(static_cast<float>(lo)));
}
template <int I>
ORTHOSET_AVX2_FMA inline __m256 lane(__m256 v) {  // lane I of each half, in all its lanes
  return _mm256_permute_ps(v, _MM_SHUFFLE(I, I, I, I));
}
ORTHOSET_AVX2_FMA inline __m256 abs(__m256 v) {
  return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
}
ORTHOSET_AVX2_FMA inline __m256 next1(__m256 v) {  // lanes (1, 2, 0, 3) of each half
  return _mm256_permute_ps(v, _MM_SHUFFLE(3, 0, 2, 1));
}
ORTHOSET_AVX2_FMA inline __m256 next2(__m256 v) {  // lanes (2, 0, 1, 3)
  return _mm256_permute_ps(v, _MM_SHUFFLE(3, 1, 0, 2));
}
ORTHOSET_AVX2_FMA inline __m256 dot3(__m256 x0, __m256 y0, __m256 x1, __m256 y1, __m256 x2, __m256 y2) {
  return _mm256_fmadd_ps(x2, y2, _mm256_fmadd_ps(x1, y1, _mm256_mul_ps(x0, y0)));
}
// Lanes 3 and 7 −inf, others 0.
ORTHOSET_AVX2_FMA inline __m256 pad_off() {
  return _mm256_setr_ps(0.0f, 0.0f, 0.0f, kNegInf, 0.0f, 0.0f, 0.0f, kNegInf);
}
// Per half: the max of its lanes (lo, hi).
ORTHOSET_AVX2_FMA inline std::array<double, 2> hmax(__m256 v) {
  v = _mm256_max_ps(v, _mm256_permute_ps(v, _MM_SHUFFLE(1, 0, 3, 2)));
  v = _mm256_max_ps(v, _mm256_permute_ps(v, _MM_SHUFFLE(2, 3, 0, 1)));
  return {static_cast<double>(_mm256_cvtss_f32(v)),
          static_cast<double>(_mm_cvtss_f32(_mm256_extractf128_ps(v, 1)))};
}
// Per half: lanes 0 + 1 + 2 (in that order, as sse::hsum3).
ORTHOSET_AVX2_FMA inline std::array<double, 2> hsum3(__m256 v) {
  const __m256 s = _mm256_add_ps(_mm256_add_ps(v, _mm256_permute_ps(v, _MM_SHUFFLE(3, 3, 3, 1))),
                                 _mm256_permute_ps(v, _MM_SHUFFLE(3, 3, 3, 2)));
  return {static_cast<double>(_mm256_cvtss_f32(s)),
          static_cast<double>(_mm_cvtss_f32(_mm256_extractf128_ps(s, 1)))};
}
// Columns c0-c2 of the 3x3 rows r0-r2 (lane 3 of each row and column 0), per half.
ORTHOSET_AVX2_FMA inline void columns(__m256 r0, __m256 r1, __m256 r2, __m256* c0, __m256* c1, __m256* c2) {
  const __m256 z = _mm256_setzero_ps();
  const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpacklo_ps(r2, z);
  const __m256 t2 = _mm256_unpackhi_ps(r0, r1), t3 = _mm256_unpackhi_ps(r2, z);
  *c0 = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(1, 0, 1, 0));
  *c1 = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(3, 2, 3, 2));
  *c2 = _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(1, 0, 1, 0));
}

// Two node pairs after the sphere: sse::BoxPairF twice (r = Aᵀ·R·B by rows, t = Aᵀ·dc).
struct BoxPair8 {
  __m256 r0, r1, r2, t, ha, hb, margin;
  std::array<double, 2> dn, margin_d;

  ORTHOSET_AVX2_FMA BoxPair8(const BvhNode* const a[2], const BvhNode* const b[2], const NodeBoundFrame& f,
                             const Vec3 dc[2], const double dist[2]) {
    for (int k = 0; k < 2; ++k) {
      dn[static_cast<size_t>(k)] = dist[k];
      margin_d[static_cast<size_t>(k)] = kNodeBoundMargin * (dist[k] + a[k]->half.sum() + b[k]->half.sum());
    }
    margin = halves(margin_d[0], margin_d[1]);
    ha = _mm256_set_m128(_mm_loadu_ps(a[1]->half_f.data()), _mm_loadu_ps(a[0]->half_f.data()));
    hb = _mm256_set_m128(_mm_loadu_ps(b[1]->half_f.data()), _mm_loadu_ps(b[0]->half_f.data()));
    const __m256 b0 = two(b[0]->axes_rows_f[0], b[1]->axes_rows_f[0]);
    const __m256 b1 = two(b[0]->axes_rows_f[1], b[1]->axes_rows_f[1]);
    const __m256 b2 = two(b[0]->axes_rows_f[2], b[1]->axes_rows_f[2]);
    __m256 m[3];  // M = R·B by rows
    for (int i = 0; i < 3; ++i) {
      const float* rot = &f.rot_f[static_cast<size_t>(3 * i)];
      m[i] = dot3(_mm256_broadcast_ss(rot), b0, _mm256_broadcast_ss(rot + 1), b1,
                  _mm256_broadcast_ss(rot + 2), b2);
    }
    const __m256 a0 = two(a[0]->axes_rows_f[0], a[1]->axes_rows_f[0]);
    const __m256 a1 = two(a[0]->axes_rows_f[1], a[1]->axes_rows_f[1]);
    const __m256 a2 = two(a[0]->axes_rows_f[2], a[1]->axes_rows_f[2]);
    r0 = dot3(lane<0>(a0), m[0], lane<0>(a1), m[1], lane<0>(a2), m[2]);
    r1 = dot3(lane<1>(a0), m[0], lane<1>(a1), m[1], lane<1>(a2), m[2]);
    r2 = dot3(lane<2>(a0), m[0], lane<2>(a1), m[1], lane<2>(a2), m[2]);
    t = dot3(a0, halves(dc[0][0], dc[1][0]), a1, halves(dc[0][1], dc[1][1]), a2, halves(dc[0][2], dc[1][2]));
  }
  // p_j = t·r.col(j), absolute.
  ORTHOSET_AVX2_FMA __m256 p() const { return dot3(lane<0>(t), r0, lane<1>(t), r1, lane<2>(t), r2); }
  ORTHOSET_AVX2_FMA __m256 abs_p() const { return abs(p()); }
  // d·(support points k..k+3) of n[0] in lanes 0-3 and of n[1] in lanes 4-7.
  static ORTHOSET_AVX2_FMA __m256 dots(const BvhNode* const n[2], size_t k, __m256 d) {
    const __m256 x =
        _mm256_set_m128(_mm_loadu_ps(n[1]->hull_x.data() + k), _mm_loadu_ps(n[0]->hull_x.data() + k));
    const __m256 y =
        _mm256_set_m128(_mm_loadu_ps(n[1]->hull_y.data() + k), _mm_loadu_ps(n[0]->hull_y.data() + k));
    const __m256 z =
        _mm256_set_m128(_mm_loadu_ps(n[1]->hull_z.data() + k), _mm_loadu_ps(n[0]->hull_z.data() + k));
    return dot3(x, lane<0>(d), y, lane<1>(d), z, lane<2>(d));
  }
  // The centre lines with the support points too (support_line: A's along t, B's along −p, both in
  // their box frames, 4 points per half and register, kSupportPoints / 4 registers): the smaller of the
  // boxes' and the points'
  // (+ eps·dn) support sums along each line.
  ORTHOSET_AVX2_FMA std::array<double, 2> support_lines(__m256 p, const BvhNode* const a[2],
                                                        const BvhNode* const b[2]) const {
    const std::array<double, 2> proj = hsum3(_mm256_fmadd_ps(hb, abs(p), _mm256_mul_ps(ha, abs(t))));
    const __m256 np = _mm256_sub_ps(_mm256_setzero_ps(), p);
    __m256 ma = dots(a, 0, t), mb = dots(b, 0, np);
    for (size_t k = 4; k < static_cast<size_t>(kSupportPoints); k += 4) {
      ma = _mm256_max_ps(ma, dots(a, k, t));
      mb = _mm256_max_ps(mb, dots(b, k, np));
    }
    const std::array<double, 2> sa = hmax(ma), sb = hmax(mb);
    std::array<double, 2> out;
    for (size_t k = 0; k < 2; ++k) {
      const double eps = static_cast<double>(a[k]->hull_eps) + static_cast<double>(b[k]->hull_eps);
      out[k] = dn[k] > 0.0 ? dn[k] - std::min(proj[k], sa[k] + sb[k] + eps * dn[k]) / dn[k] - margin_d[k]
                           : -std::numeric_limits<double>::infinity();
    }
    return out;
  }
  // The centre lines (−inf where the centres coincide).
  ORTHOSET_AVX2_FMA std::array<double, 2> lines(__m256 ap) const {
    const std::array<double, 2> proj = hsum3(_mm256_fmadd_ps(hb, ap, _mm256_mul_ps(ha, abs(t))));
    std::array<double, 2> out;
    for (size_t k = 0; k < 2; ++k)
      out[k] = dn[k] > 0.0 ? dn[k] - proj[k] / dn[k] - margin_d[k] : -std::numeric_limits<double>::infinity();
    return out;
  }
  // The 6 face axes by lanes (A's axes i, B's axes j; lanes 3 and 7 −inf).
  ORTHOSET_AVX2_FMA void face_lanes(__m256 ap, __m256* out_a, __m256* out_b) const {
    const __m256 ra_b = dot3(lane<0>(ha), abs(r0), lane<1>(ha), abs(r1), lane<2>(ha), abs(r2));
    *out_b = _mm256_add_ps(_mm256_sub_ps(_mm256_sub_ps(_mm256_sub_ps(ap, ra_b), hb), margin), pad_off());
    __m256 c0, c1, c2;
    columns(r0, r1, r2, &c0, &c1, &c2);
    const __m256 rb_a = dot3(lane<0>(hb), abs(c0), lane<1>(hb), abs(c1), lane<2>(hb), abs(c2));
    *out_a = _mm256_add_ps(_mm256_sub_ps(_mm256_sub_ps(_mm256_sub_ps(abs(t), ha), rb_a), margin), pad_off());
  }
  // e[j]: the edge axes e_i × r.col(j) by lanes i (lanes 3 and 7 −inf); see sse::BoxPairF::edge.
  ORTHOSET_AVX2_FMA void edge_lanes(__m256 e[3]) const { edge_values<true>(e); }
  // The edge axes' numerators (unnormalised, margin subtracted; lanes 3, 7 are −margin): a lane
  // separates its boxes when its numerator is > 0.
  ORTHOSET_AVX2_FMA void edge_numerators(__m256 e[3]) const { edge_values<false>(e); }
  template <bool kNormalised>
  ORTHOSET_AVX2_FMA void edge_values(__m256 e[3]) const {
    __m256 c0, c1, c2;
    columns(r0, r1, r2, &c0, &c1, &c2);
    const __m256 ac0 = abs(c0), ac1 = abs(c1), ac2 = abs(c2);
    const __m256 hb0 = lane<0>(hb), hb1 = lane<1>(hb), hb2 = lane<2>(hb);
    e[0] = edge_value<kNormalised>(c0, ac1, ac2, hb1, hb2);
    e[1] = edge_value<kNormalised>(c1, ac2, ac0, hb2, hb0);
    e[2] = edge_value<kNormalised>(c2, ac0, ac1, hb0, hb1);
  }
  template <bool kNormalised>
  ORTHOSET_AVX2_FMA __m256 edge_value(__m256 c, __m256 acj1, __m256 acj2, __m256 hbj1, __m256 hbj2) const {
    if constexpr (kNormalised) return edge(c, acj1, acj2, hbj1, hbj2);
    return edge_num(c, acj1, acj2, hbj1, hbj2);
  }
  ORTHOSET_AVX2_FMA __m256 edge_num(__m256 c, __m256 acj1, __m256 acj2, __m256 hbj1, __m256 hbj2) const {
    const __m256 x1 = next1(c), x2 = next2(c);  // r(i1, j), r(i2, j)
    const __m256 tl = abs(_mm256_fmsub_ps(next2(t), x1, _mm256_mul_ps(next1(t), x2)));
    const __m256 ra = _mm256_fmadd_ps(next2(ha), abs(x1), _mm256_mul_ps(next1(ha), abs(x2)));
    const __m256 rb = _mm256_fmadd_ps(hbj2, acj1, _mm256_mul_ps(hbj1, acj2));
    return _mm256_sub_ps(_mm256_sub_ps(_mm256_sub_ps(tl, ra), rb), margin);
  }
  ORTHOSET_AVX2_FMA __m256 edge(__m256 c, __m256 acj1, __m256 acj2, __m256 hbj1, __m256 hbj2) const {
    const __m256 tiny = _mm256_set1_ps(1e-12f);
    const __m256 x1 = next1(c), x2 = next2(c);  // r(i1, j), r(i2, j)
    const __m256 len2 = _mm256_fmadd_ps(x2, x2, _mm256_mul_ps(x1, x1));
    const __m256 num = edge_num(c, acj1, acj2, hbj1, hbj2);
    const __m256 ok = _mm256_cmp_ps(len2, tiny, _CMP_GT_OQ);
    const __m256 v = _mm256_div_ps(num, _mm256_sqrt_ps(_mm256_max_ps(len2, tiny)));
    return _mm256_blendv_ps(_mm256_set1_ps(kNegInf), v, ok);  // lanes 3, 7: len2 = 0
  }
};

// The mapped centres and their distances (double, as node_lower_bound_f).
struct Centres {
  Vec3 dc[2];
  double dn2[2], dn[2];
  ORTHOSET_AVX2_FMA Centres(const BvhNode* const a[2], const BvhNode* const b[2], const Pose& rel) {
    for (int k = 0; k < 2; ++k) {
      dc[k] = rel.apply(b[k]->center) - a[k]->center;
      dn2[k] = dc[k].squaredNorm();
    }
  }
  ORTHOSET_AVX2_FMA void roots() {
    for (int k = 0; k < 2; ++k) dn[k] = std::sqrt(dn2[k]);
  }
};

}  // namespace avx
}  // namespace

ORTHOSET_AVX2_FMA std::array<double, 2> node_lower_bounds2(const BvhNode& a0, const BvhNode& b0,
                                                           const BvhNode& a1, const BvhNode& b1,
                                                           const NodeBoundFrame& f, double enough) {
  const BvhNode* const a[2] = {&a0, &a1};
  const BvhNode* const b[2] = {&b0, &b1};
  avx::Centres c(a, b, f.rel);
  // Both spheres apart by at least `enough`: decided on the squares, before the square roots (the
  // value returned is then `enough` itself, still a lower bound; 1e-12 of slack against rounding).
  const auto sphere_apart = [&](int k) {
    const double q = enough + a[k]->radius + b[k]->radius;
    return q <= 0.0 || c.dn2[k] >= q * q * (1.0 + 1e-12);
  };
  if (sphere_apart(0) && sphere_apart(1)) return {enough, enough};
  c.roots();
  std::array<double, 2> s = {c.dn[0] - a0.radius - b0.radius, c.dn[1] - a1.radius - b1.radius};
  const auto done = [&] { return s[0] >= enough && s[1] >= enough; };
  if (done()) return s;
  const avx::BoxPair8 box(a, b, f, c.dc, c.dn);
  const __m256 p = box.p(), ap = avx::abs(p);
  const std::array<double, 2> line = box.support_lines(p, a, b);
  for (size_t k = 0; k < 2; ++k) s[k] = std::max(s[k], line[k]);
  if (done()) return s;
  __m256 face_a, face_b;
  box.face_lanes(ap, &face_a, &face_b);
  const std::array<double, 2> faces = avx::hmax(_mm256_max_ps(face_a, face_b));
  for (size_t k = 0; k < 2; ++k) s[k] = std::max(s[k], faces[k]);
  if (done()) return s;
  __m256 e[3];
  box.edge_lanes(e);
  const std::array<double, 2> edges = avx::hmax(_mm256_max_ps(_mm256_max_ps(e[0], e[1]), e[2]));
  for (size_t k = 0; k < 2; ++k) s[k] = std::max(s[k], edges[k]);
  return s;
}

ORTHOSET_AVX2_FMA OverlapKeys node_overlaps2(const BvhNode& a0, const BvhNode& b0, const BvhNode& a1,
                                             const BvhNode& b1, const NodeBoundFrame& f) {
  const BvhNode* const a[2] = {&a0, &a1};
  const BvhNode* const b[2] = {&b0, &b1};
  avx::Centres c(a, b, f.rel);
  c.roots();
  OverlapKeys out;
  out.sphere = {c.dn[0] - a0.radius - b0.radius, c.dn[1] - a1.radius - b1.radius};
  out.separated = {out.sphere[0] > 0.0, out.sphere[1] > 0.0};
  const auto done = [&] { return out.separated[0] && out.separated[1]; };
  if (done()) return out;
  const avx::BoxPair8 box(a, b, f, c.dc, c.dn);
  const __m256 ap = box.abs_p();
  const std::array<double, 2> line = box.lines(ap);
  __m256 face_a, face_b;
  box.face_lanes(ap, &face_a, &face_b);
  const std::array<double, 2> faces = avx::hmax(_mm256_max_ps(face_a, face_b));
  for (size_t k = 0; k < 2; ++k) out.separated[k] = out.separated[k] || line[k] > 0.0 || faces[k] > 0.0;
  if (done()) return out;
  __m256 e[3];
  box.edge_numerators(e);
  const std::array<double, 2> edges = avx::hmax(_mm256_max_ps(_mm256_max_ps(e[0], e[1]), e[2]));
  for (size_t k = 0; k < 2; ++k) out.separated[k] = out.separated[k] || edges[k] > 0.0;
  return out;
}

ORTHOSET_AVX2_FMA std::array<NodeSeparations, 2> node_separations2(const BvhNode& a0, const BvhNode& b0,
                                                                   const BvhNode& a1, const BvhNode& b1,
                                                                   const NodeBoundFrame& f, double floor) {
  const BvhNode* const a[2] = {&a0, &a1};
  const BvhNode* const b[2] = {&b0, &b1};
  avx::Centres c(a, b, f.rel);
  c.roots();
  const avx::BoxPair8 box(a, b, f, c.dc, c.dn);
  const __m256 ap = box.abs_p();
  const std::array<double, 2> line = box.lines(ap);
  alignas(32) float face_a[8], face_b[8];
  __m256 va, vb;
  box.face_lanes(ap, &va, &vb);
  _mm256_store_ps(face_a, va);
  _mm256_store_ps(face_b, vb);
  std::array<NodeSeparations, 2> out;
  BoxLane best[2];
  bool edges = false;
  for (size_t k = 0; k < 2; ++k) {
    set_line(&out[k], *a[k], *b[k], c.dc[k], c.dn[k], line[k]);
    best[k] = best_face_lane(face_a + 4 * k, face_b + 4 * k, floor);
    edges = edges || needs_edges(best[k], out[k], floor);
  }
  if (edges) {
    __m256 e[3];
    box.edge_lanes(e);
    alignas(32) float lanes[3][8];
    for (size_t j = 0; j < 3; ++j) _mm256_store_ps(lanes[j], e[j]);
    for (size_t k = 0; k < 2; ++k)
      if (needs_edges(best[k], out[k], floor))
        best_edge_lane(lanes[0] + 4 * k, lanes[1] + 4 * k, lanes[2] + 4 * k, &best[k]);
  }
  for (size_t k = 0; k < 2; ++k) set_box(&out[k], best[k], *a[k], *b[k], f.rel, c.dc[k]);
  return out;
}

#else  // no SSE: the 4-lane functions (themselves the double bounds there), twice

std::array<double, 2> node_lower_bounds2(const BvhNode& a0, const BvhNode& b0, const BvhNode& a1,
                                         const BvhNode& b1, const NodeBoundFrame& f, double enough) {
  return {distance_lower_bound_f(a0, b0, f, enough), distance_lower_bound_f(a1, b1, f, enough)};
}

std::array<NodeSeparations, 2> node_separations2(const BvhNode& a0, const BvhNode& b0, const BvhNode& a1,
                                                 const BvhNode& b1, const NodeBoundFrame& f, double floor) {
  return {node_separations_f(a0, b0, f, floor), node_separations_f(a1, b1, f, floor)};
}

OverlapKeys node_overlaps2(const BvhNode& a0, const BvhNode& b0, const BvhNode& a1, const BvhNode& b1,
                           const NodeBoundFrame& f) {
  return node_overlaps_f(a0, b0, a1, b1, f);
}

#endif

}  // namespace orthoset::detail
