#include "orthoset/collision/triangle_pair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace orthoset {

Vec3 closest_point_on_triangle(const Vec3& p, const Triangle& t, TriangleFeature* feature) {
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, 5.1.5), written out here.
  const Vec3& a = t[0];
  const Vec3& b = t[1];
  const Vec3& c = t[2];
  TriangleFeature f = TriangleFeature::kFace;
  Vec3 out;
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    f = TriangleFeature::kVertex0;
    out = a;
  } else {
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    const double vc = d1 * d4 - d3 * d2;
    const double vb = d5 * d2 - d1 * d6;
    const double va = d3 * d6 - d5 * d4;
    if (d3 >= 0.0 && d4 <= d3) {
      f = TriangleFeature::kVertex1;
      out = b;
    } else if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
      f = TriangleFeature::kEdge0;
      out = a + (d1 / (d1 - d3)) * ab;
    } else if (d6 >= 0.0 && d5 <= d6) {
      f = TriangleFeature::kVertex2;
      out = c;
    } else if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
      f = TriangleFeature::kEdge2;
      out = a + (d2 / (d2 - d6)) * ac;
    } else if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
      f = TriangleFeature::kEdge1;
      out = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    } else {
      const double sum = va + vb + vc;
      if (sum > 0.0) {
        const double denom = 1.0 / sum;
        out = a + ab * (vb * denom) + ac * (vc * denom);
      } else {  // degenerate triangle: fall back on its longest edge
        Vec3 c1, c2;
        segment_segment_sq(p, p, a, b, &c1, &out);
        double best = (out - p).squaredNorm();
        f = TriangleFeature::kEdge0;
        if (segment_segment_sq(p, p, b, c, &c1, &c2) < best) {
          out = c2;
          best = (c2 - p).squaredNorm();
          f = TriangleFeature::kEdge1;
        }
        if (segment_segment_sq(p, p, c, a, &c1, &c2) < best) {
          out = c2;
          f = TriangleFeature::kEdge2;
        }
      }
    }
  }
  if (feature) *feature = f;
  return out;
}

double segment_segment_sq(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3* c1,
                          Vec3* c2) {
  // Closest points of two segments (Ericson 5.1.9), written out here.
  constexpr double kEps = 1e-300;
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *c1 = p1 + d1 * s;
  *c2 = p2 + d2 * t;
  return (*c1 - *c2).squaredNorm();
}

namespace {

// Does segment [p, q] cross triangle t (normal n, unnormalised)? Coplanar segments return false
// (their contacts are found by the edge-edge and vertex tests).
bool segment_crosses_triangle(const Vec3& p, const Vec3& q, const Triangle& t, const Vec3& n, Vec3* x) {
  const double dp = n.dot(p - t[0]);
  const double dq = n.dot(q - t[0]);
  if ((dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0) || dp == dq) return false;
  const Vec3 hit = p + (dp / (dp - dq)) * (q - p);
  if (n.dot((t[1] - t[0]).cross(hit - t[0])) < 0.0) return false;
  if (n.dot((t[2] - t[1]).cross(hit - t[1])) < 0.0) return false;
  if (n.dot((t[0] - t[2]).cross(hit - t[2])) < 0.0) return false;
  *x = hit;
  return true;
}

bool point_in_coplanar_triangle(const Vec3& p, const Triangle& t, const Vec3& n) {
  return n.dot((t[1] - t[0]).cross(p - t[0])) >= 0.0 && n.dot((t[2] - t[1]).cross(p - t[1])) >= 0.0 &&
         n.dot((t[0] - t[2]).cross(p - t[2])) >= 0.0;
}

// Signs of the vertices of `t` against the plane (n, o): returns true when all strictly on one side.
bool strictly_one_side(const Triangle& t, const Vec3& n, const Vec3& o, double* d) {
  d[0] = n.dot(t[0] - o);
  d[1] = n.dot(t[1] - o);
  d[2] = n.dot(t[2] - o);
  return (d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0) || (d[0] < 0.0 && d[1] < 0.0 && d[2] < 0.0);
}

}  // namespace

bool triangles_intersect(const Triangle& a, const Triangle& b, Vec3* point) {
  const Vec3 na = (a[1] - a[0]).cross(a[2] - a[0]);
  double db[3];
  if (strictly_one_side(b, na, a[0], db)) return false;
  const Vec3 nb = (b[1] - b[0]).cross(b[2] - b[0]);
  double da[3];
  if (strictly_one_side(a, nb, b[0], da)) return false;
  Vec3 x;
  Vec3& out = point ? *point : x;
  const bool coplanar = db[0] == 0.0 && db[1] == 0.0 && db[2] == 0.0;
  if (!coplanar) {
    for (int i = 0; i < 3; ++i) {
      if (segment_crosses_triangle(a[i], a[(i + 1) % 3], b, nb, &out)) return true;
      if (segment_crosses_triangle(b[i], b[(i + 1) % 3], a, na, &out)) return true;
    }
    // With no vertex on the other's plane, each triangle meets the other's plane in a segment whose
    // ends lie strictly inside two of its edges; the triangles share a point only if an end of one
    // segment lies in the other triangle, i.e. an edge crosses it: the loop above has seen it. Only a
    // vertex on the other plane (an edge in it, or touching at a vertex) needs the edge tests below.
    const auto on_plane = [](const double* d) { return d[0] == 0.0 || d[1] == 0.0 || d[2] == 0.0; };
    if (!on_plane(da) && !on_plane(db)) return false;
  }
  // Coplanar (or touching along a line in the plane): edges meeting, or one containing the other.
  Vec3 c1, c2;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (segment_segment_sq(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3], &c1, &c2) == 0.0) {
        out = c1;
        return true;
      }
    }
  }
  if (coplanar) {
    if (point_in_coplanar_triangle(a[0], b, nb)) {
      out = a[0];
      return true;
    }
    if (point_in_coplanar_triangle(b[0], a, na)) {
      out = b[0];
      return true;
    }
  }
  return false;
}

double triangle_plane_bound(const Triangle& a, const Triangle& b, Vec3* normal) {
  double best = 0.0;
  auto side = [&](const Triangle& x, const Triangle& y, double sign) {
    const Vec3 n = (x[1] - x[0]).cross(x[2] - x[0]);
    const double len = n.norm();
    if (!(len > 0.0)) return;
    const double d0 = n.dot(y[0] - x[0]), d1 = n.dot(y[1] - x[0]), d2 = n.dot(y[2] - x[0]);
    double m;
    if (d0 > 0.0 && d1 > 0.0 && d2 > 0.0) {
      m = std::min({d0, d1, d2}) / len;
      if (m > best) {
        best = m;
        *normal = sign * n / len;
      }
    } else if (d0 < 0.0 && d1 < 0.0 && d2 < 0.0) {
      m = -std::max({d0, d1, d2}) / len;
      if (m > best) {
        best = m;
        *normal = -sign * n / len;
      }
    }
  };
  side(a, b, 1.0);
  side(b, a, -1.0);
  return best;
}

namespace {
// Squared distance of two axis-aligned boxes [lo, hi]: a lower bound of the squared distance of
// anything inside them.
double box_gap2(const Vec3& lo1, const Vec3& hi1, const Vec3& lo2, const Vec3& hi2) {
  const Vec3 gap = (lo1 - hi2).cwiseMax(lo2 - hi1).cwiseMax(0.0);
  return gap.squaredNorm();
}
}  // namespace

double triangle_distance(const Triangle& a, const Triangle& b, Vec3* pa, Vec3* pb, double limit) {
  Vec3 x;
  if (triangles_intersect(a, b, &x)) {
    *pa = *pb = x;
    return 0.0;
  }
  return separated_triangle_distance(a, b, pa, pb, limit);
}

double separated_triangle_distance(const Triangle& a, const Triangle& b, Vec3* pa, Vec3* pb, double limit) {
  // best: the smallest squared distance so far, starting at limit²; a test whose boxes are at least
  // that far apart cannot give less (without a limit every test runs).
  double best = limit * limit;
  Vec3 c1, c2;
  Vec3 lo_a[3], hi_a[3], lo_b[3], hi_b[3];  // edge k (vertex k -> k + 1) boxes
  for (int i = 0; i < 3; ++i) {
    lo_a[i] = a[static_cast<size_t>(i)].cwiseMin(a[static_cast<size_t>((i + 1) % 3)]);
    hi_a[i] = a[static_cast<size_t>(i)].cwiseMax(a[static_cast<size_t>((i + 1) % 3)]);
    lo_b[i] = b[static_cast<size_t>(i)].cwiseMin(b[static_cast<size_t>((i + 1) % 3)]);
    hi_b[i] = b[static_cast<size_t>(i)].cwiseMax(b[static_cast<size_t>((i + 1) % 3)]);
  }
  const Vec3 box_lo_a = lo_a[0].cwiseMin(lo_a[1]), box_hi_a = hi_a[0].cwiseMax(hi_a[1]);
  const Vec3 box_lo_b = lo_b[0].cwiseMin(lo_b[1]), box_hi_b = hi_b[0].cwiseMax(hi_b[1]);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (box_gap2(lo_a[i], hi_a[i], lo_b[j], hi_b[j]) >= best) continue;
      const double d =
          segment_segment_sq(a[static_cast<size_t>(i)], a[static_cast<size_t>((i + 1) % 3)],
                             b[static_cast<size_t>(j)], b[static_cast<size_t>((j + 1) % 3)], &c1, &c2);
      if (d < best) {
        best = d;
        *pa = c1;
        *pb = c2;
      }
    }
  }
  for (size_t i = 0; i < 3; ++i) {
    if (box_gap2(a[i], a[i], box_lo_b, box_hi_b) < best) {
      const Vec3 qb = closest_point_on_triangle(a[i], b);
      const double d = (qb - a[i]).squaredNorm();
      if (d < best) {
        best = d;
        *pa = a[i];
        *pb = qb;
      }
    }
    if (box_gap2(b[i], b[i], box_lo_a, box_hi_a) < best) {
      const Vec3 qa = closest_point_on_triangle(b[i], a);
      const double e = (qa - b[i]).squaredNorm();
      if (e < best) {
        best = e;
        *pa = qa;
        *pb = b[i];
      }
    }
  }
  return best < limit * limit ? std::sqrt(best) : limit;
}

}  // namespace orthoset
