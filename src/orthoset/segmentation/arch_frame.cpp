#include "orthoset/segmentation/arch_frame.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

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
  double x = px;
  for (int it = 0; it < 8; ++it) {
    const double g = (x - px) + 2 * c * x * (c * x * x + py);
    const double hss = 1 + 2 * c * (3 * c * x * x + py);
    if (hss <= 1e-9) break;
    x -= g / hss;
  }
  return arc_length(curvature, x);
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
