#include "orthoset/segmentation/arch_frame.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"

namespace orthoset {
namespace {

double arc_length(double c, double x) {  // of y = -c x² from 0 to x
  const double a = 2.0 * c * std::abs(x);
  if (c < 1e-12) return x;
  const double s = (a * std::sqrt(1 + a * a) + std::asinh(a)) / (4.0 * c);
  return x < 0 ? -s : s;
}

}  // namespace

double ArchFrame::arch_position(const Vec3& p) const {
  // Foot of the perpendicular from (px, py) onto y = -c x²: minimise (x - px)² + (c x² + py)² by Newton.
  const Vec3 q = local(p);
  const double c = curvature, px = q.x(), py = q.y();
  // Newton steps, each at most 5 mm (a point deep inside the parabola has two feet and a Hessian near 0
  // between them, where a full step would run off to the far side: kilometres, on real scans).
  double x = px;
  for (int it = 0; it < 12; ++it) {
    const double g = (x - px) + 2 * c * x * (c * x * x + py);
    const double hss = 1 + 2 * c * (3 * c * x * x + py);
    const double step = hss > 1e-9 ? g / hss : g;
    x -= std::clamp(step, -5.0, 5.0);
  }
  return arc_length(curvature, x);
}

double CrownCurve::y(double x) const {
  return a[0] + x * (a[1] + x * (a[2] + x * (a[3] + x * a[4])));
}

double CrownCurve::dy(double x) const {
  return a[1] + x * (2 * a[2] + x * (3 * a[3] + x * 4 * a[4]));
}

std::pair<double, double> CrownCurve::locate(const Vec3& p) const {
  const Vec3 q = frame.local(p);
  const double px = q.x(), py = q.y();
  // Foot of the perpendicular: minimise (x - px)² + (y(x) - py)² by Newton, from the nearest of the
  // curve's points 2 mm apart in x (a point inside a deep arch has several local feet).
  double x = x_min, best = std::numeric_limits<double>::infinity();
  for (double xs = x_min; xs <= x_max; xs += 2.0) {
    const double e = (xs - px) * (xs - px) + (y(xs) - py) * (y(xs) - py);
    if (e < best) best = e, x = xs;
  }
  for (int it = 0; it < 6; ++it) {
    const double yx = y(x), d1 = dy(x);
    const double d2 = 2 * a[2] + x * (6 * a[3] + x * 12 * a[4]);
    const double g = (x - px) + (yx - py) * d1;
    const double hs = 1 + d1 * d1 + (yx - py) * d2;
    if (hs <= 1e-9) break;
    x = std::clamp(x - g / hs, x_min, x_max);
  }
  const double t = (x - x_min) / step;
  const size_t i = std::min(static_cast<size_t>(std::max(0.0, t)), arc.size() - 2);
  const double f = std::clamp(t - static_cast<double>(i), 0.0, 1.0);
  double s = arc[i] + f * (arc[i + 1] - arc[i]);
  // Beyond the table's ends, continue along the tangent.
  const double d1 = dy(x);
  const double n = std::sqrt(1 + d1 * d1);
  const double off = (py - y(x)) / n;
  if (px > x_max || px < x_min) s += (px - x) * n;
  return {s, off};
}

CrownCurve fit_crown_curve(const ArchFrame& frame, const std::vector<Vec3>& points,
                           const std::vector<double>& weights, double outlier) {
  CrownCurve c;
  c.frame = frame;
  c.a = {0, 0, -frame.curvature, 0, 0};
  std::vector<double> px, py, w;
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 q = frame.local(points[i]);
    px.push_back(q.x()), py.push_back(q.y()), w.push_back(weights[i]);
  }
  for (int round = 0; round < 3; ++round) {
    Eigen::Matrix<double, 5, 5> A = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> r = Eigen::Matrix<double, 5, 1>::Zero();
    int used = 0;
    for (size_t i = 0; i < px.size(); ++i) {
      if (w[i] <= 0) continue;
      if (round > 0 && std::abs(py[i] - c.y(px[i])) > outlier) continue;
      Eigen::Matrix<double, 5, 1> b;
      b << 1, px[i], px[i] * px[i], px[i] * px[i] * px[i], px[i] * px[i] * px[i] * px[i];
      A += w[i] * b * b.transpose();
      r += w[i] * b * py[i];
      ++used;
    }
    if (used < 6) break;
    A.diagonal() += Eigen::Matrix<double, 5, 1>(1e-9, 1e-7, 1e-5, 1e-3, 1e-1) * A(0, 0) * 1e-6;
    const Eigen::Matrix<double, 5, 1> sol = A.ldlt().solve(r);
    if (!sol.allFinite()) break;
    for (int j = 0; j < 5; ++j) c.a[static_cast<size_t>(j)] = sol[j];
  }
  double lo = 0, hi = 0;
  for (size_t i = 0; i < px.size(); ++i)
    if (w[i] > 0) lo = std::min(lo, px[i]), hi = std::max(hi, px[i]);
  c.x_min = lo - 5, c.x_max = hi + 5;
  // Apex: the most anterior point of the curve between the extreme points.
  double best = -std::numeric_limits<double>::infinity();
  for (double x = 0.5 * c.x_min; x <= 0.5 * c.x_max; x += 0.1)
    if (c.y(x) > best) best = c.y(x), c.x_apex = x;
  const size_t m = static_cast<size_t>(std::ceil((c.x_max - c.x_min) / c.step)) + 1;
  c.arc.assign(std::max<size_t>(m, 2), 0.0);
  for (size_t i = 1; i < c.arc.size(); ++i) {
    const double x = c.x_min + (static_cast<double>(i) - 0.5) * c.step;
    c.arc[i] = c.arc[i - 1] + c.step * std::sqrt(1 + c.dy(x) * c.dy(x));
  }
  const double t = (c.x_apex - c.x_min) / c.step;
  const size_t i = std::min(static_cast<size_t>(std::max(0.0, t)), c.arc.size() - 2);
  const double zero = c.arc[i] + (t - static_cast<double>(i)) * (c.arc[i + 1] - c.arc[i]);
  for (double& v : c.arc) v -= zero;
  return c;
}

double mirror_axis_position(const CrownCurve& curve, const std::vector<Vec3>& points,
                            const std::vector<double>& weights, double outlier, double max_angle,
                            double max_shift) {
  const double xa = curve.x_apex, ya = curve.y(xa);
  std::vector<double> px, py, w;
  for (size_t i = 0; i < points.size(); ++i) {
    if (weights[i] <= 0) continue;
    const Vec3 q = curve.frame.local(points[i]);
    if (std::abs(q.y() - curve.y(q.x())) > outlier) continue;
    px.push_back(q.x() - xa), py.push_back(q.y() - ya), w.push_back(weights[i]);
  }
  if (px.size() < 6) return 0.0;
  double best = std::numeric_limits<double>::infinity(), bu = 0, bv = 0, bt = 0;
  auto fit = [&](double t, double u0) {
    const double ct = std::cos(t), st = std::sin(t);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    double vv = 0;
    for (size_t i = 0; i < px.size(); ++i) {
      const double u = px[i] * ct + py[i] * st - u0, v = -px[i] * st + py[i] * ct;
      const double u2 = u * u;
      const Eigen::Vector3d b(1.0, u2, u2 * u2);
      A += w[i] * b * b.transpose();
      r += w[i] * b * v;
      vv += w[i] * v * v;
    }
    A.diagonal() += Eigen::Vector3d(1e-9, 1e-7, 1e-5) * A(0, 0) * 1e-6;
    const Eigen::Vector3d sol = A.ldlt().solve(r);
    const double res = vv - sol.dot(r);  // weighted residual of the least-squares fit
    if (res < best) best = res, bu = u0, bv = sol[0], bt = t;
  };
  // A coarse grid (1 degree, 0.5 mm), then finer ones around the best so far (steps / 5, twice).
  for (double deg = -max_angle; deg <= max_angle + 1e-9; deg += 1.0)
    for (double u0 = -max_shift; u0 <= max_shift + 1e-9; u0 += 0.5) fit(deg * M_PI / 180.0, u0);
  for (double dt = 0.2, du = 0.1; dt > 0.005; dt /= 5, du /= 5) {
    const double t0 = bt, c0 = bu;
    for (int i = -10; i <= 10; ++i)
      for (int j = -10; j <= 10; ++j) fit(t0 + dt * i * M_PI / 180.0, c0 + du * j);
  }
  // The axis' vertex (u0, b0) back to the frame's coordinates, then along the curve.
  const double ct = std::cos(bt), st = std::sin(bt);
  const double x = xa + bu * ct - bv * st, y = ya + bu * st + bv * ct;
  const ArchFrame& f = curve.frame;
  return curve.locate(f.origin + x * f.lateral + y * f.anterior).first;
}

ArchFrame find_arch_frame(const Mesh& mesh, const MeshTopology& topo, const Curvature& curvature) {
  const int n = mesh.num_vertices();
  if (n < 10) throw InvalidInput("arch frame: the mesh has too few vertices");
  (void)topo;
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : mesh.positions) c += p;
  c /= n;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const Vec3& p : mesh.positions) C += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Vec3 axis = es.eigenvectors().col(0);
  Vec3 vector_area = Vec3::Zero();
  for (int f = 0; f < mesh.num_faces(); ++f) vector_area += face_normal(mesh, f) * face_area(mesh, f);
  double sign = vector_area.dot(axis);
  if (std::abs(sign) < 0.05 * surface_area(mesh)) {
    // Closed scan: cusps (convex, k_max large) sit on the occlusal side.
    double s = 0;
    for (int v = 0; v < n; ++v)
      if (curvature.k_max[static_cast<size_t>(v)] > 0.5)
        s += (mesh.positions[static_cast<size_t>(v)] - c).dot(axis);
    sign = s;
  }
  ArchFrame fr;
  fr.occlusal = sign >= 0 ? axis : Vec3(-axis);
  // High part of the surface: the crowns.
  std::vector<double> h(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v)
    h[static_cast<size_t>(v)] = (mesh.positions[static_cast<size_t>(v)] - c).dot(fr.occlusal);
  std::vector<double> sorted = h;
  std::nth_element(sorted.begin(), sorted.begin() + n * 7 / 10, sorted.end());
  const double h70 = sorted[static_cast<size_t>(n * 7 / 10)];
  std::vector<Vec3> top;
  for (int v = 0; v < n; ++v)
    if (h[static_cast<size_t>(v)] >= h70) top.push_back(mesh.positions[static_cast<size_t>(v)]);
  const Vec3 e1 = es.eigenvectors().col(2), e2 = fr.occlusal.cross(e1).normalized();
  const Vec3 u1 = (e1 - e1.dot(fr.occlusal) * fr.occlusal).normalized();
  (void)e2;
  const Vec3 u2 = fr.occlusal.cross(u1);
  // Fit y = a x² + b x + d for every in-plane direction; keep the best fit with a < 0.
  double best = std::numeric_limits<double>::infinity();
  for (int deg = 0; deg < 360; deg += 2) {
    const double t = deg * M_PI / 180.0;
    const Vec3 ant = std::cos(t) * u1 + std::sin(t) * u2;
    const Vec3 lat = ant.cross(fr.occlusal);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (const Vec3& p : top) {
      const double x = (p - c).dot(lat), y = (p - c).dot(ant);
      const Eigen::Vector3d r(x * x, x, 1.0);
      A += r * r.transpose();
      rhs += r * y;
    }
    const Eigen::Vector3d q = A.ldlt().solve(rhs);
    if (!(q[0] < 0)) continue;
    double res = 0;
    for (const Vec3& p : top) {
      const double x = (p - c).dot(lat), y = (p - c).dot(ant);
      const double e = y - (q[0] * x * x + q[1] * x + q[2]);
      res += e * e;
    }
    if (res < best) {
      best = res;
      const double x0 = -q[1] / (2 * q[0]);
      const double y0 = q[0] * x0 * x0 + q[1] * x0 + q[2];
      fr.anterior = ant;
      fr.lateral = lat;
      fr.curvature = -q[0];
      fr.origin = c + x0 * lat + y0 * ant;
    }
  }
  return fr;
}

}  // namespace orthoset
