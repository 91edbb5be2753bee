#include "orthoset/teeth/tooth_frame.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>

#include "orthoset/mesh/error.hpp"

namespace orthoset {

Eigen::Matrix3d ToothFrame::axes() const {
  Eigen::Matrix3d m;
  m.col(0) = mesial;
  m.col(1) = buccal;
  m.col(2) = occlusal;
  return m;
}

int arch_position(int fdi) noexcept {
  const int q = fdi / 10, p = fdi % 10;
  const bool right = q == 1 || q == 4 || q == 5 || q == 8;
  return right ? -p : p;
}

ArchFrames tooth_frames(const Mesh& arch, const ArchParts& parts) {
  if (parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput("tooth frames: the segmentation does not belong to this arch (vertex counts differ)");
  }
  ArchFrames out;
  const size_t nt = parts.teeth.size();
  out.teeth.resize(nt);
  std::vector<Vec3> normals(nt);
  std::vector<double> areas(nt, 0.0);
  Vec3 mean_normal = Vec3::Zero();
  for (size_t t = 0; t < nt; ++t) {
    const ToothPart& tooth = parts.teeth[t];
    ToothFrame& fr = out.teeth[t];
    fr.fdi = tooth.fdi;
    Vec3 c = Vec3::Zero();
    double area = 0;
    for (const Face& f : tooth.crown.faces) {
      const Vec3& a = tooth.crown.positions[static_cast<size_t>(f[0])];
      const Vec3& b = tooth.crown.positions[static_cast<size_t>(f[1])];
      const Vec3& d = tooth.crown.positions[static_cast<size_t>(f[2])];
      const double w = 0.5 * (b - a).cross(d - a).norm();
      c += w * (a + b + d) / 3.0;
      area += w;
    }
    fr.origin = area > 0 ? Vec3(c / area) : tooth.crown.positions.front();
    areas[t] = area;
    // Least-squares plane of the margin.
    Vec3 mc = Vec3::Zero();
    for (int v : tooth.margin) mc += arch.positions[static_cast<size_t>(v)];
    mc /= static_cast<double>(tooth.margin.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int v : tooth.margin) {
      const Vec3 d = arch.positions[static_cast<size_t>(v)] - mc;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    Vec3 n = es.eigenvectors().col(0);
    if (n.dot(fr.origin - mc) < 0) n = -n;
    normals[t] = n;
    mean_normal += area * n;
  }
  out.occlusal = mean_normal.normalized();
  Vec3 centre = Vec3::Zero();
  for (const auto& fr : out.teeth) centre += fr.origin;
  out.centre = centre / static_cast<double>(std::max<size_t>(nt, 1));

  std::map<int, size_t> by_position;
  for (size_t t = 0; t < nt; ++t) by_position[arch_position(out.teeth[t].fdi)] = t;
  for (size_t t = 0; t < nt; ++t) {
    ToothFrame& fr = out.teeth[t];
    fr.occlusal = normals[t].dot(out.occlusal) < std::cos(M_PI / 4) ? out.occlusal : normals[t];
    const int s = arch_position(fr.fdi);
    const int step = s > 0 ? 1 : -1;
    // Mesial neighbour: one position closer to the midline, or the other central incisor.
    const int mesial_pos = std::abs(s) == 1 ? -s : s - step;
    const int distal_pos = s + step;
    const Vec3 pm = by_position.count(mesial_pos) ? out.teeth[by_position[mesial_pos]].origin : fr.origin;
    const Vec3 pd = by_position.count(distal_pos) ? out.teeth[by_position[distal_pos]].origin : fr.origin;
    Vec3 m = pm - pd;
    if (m.norm() < 1e-9) m = out.occlusal.cross(fr.origin - out.centre);  // lone tooth: any arch tangent
    m -= m.dot(fr.occlusal) * fr.occlusal;
    if (m.norm() < 1e-9) m = fr.occlusal.unitOrthogonal();
    fr.mesial = m.normalized();
    Vec3 b = fr.occlusal.cross(fr.mesial);
    Vec3 out_dir = fr.origin - out.centre;
    out_dir -= out_dir.dot(fr.occlusal) * fr.occlusal;
    if (b.dot(out_dir) < 0) b = -b;
    fr.buccal = b.normalized();
    fr.handedness = fr.mesial.cross(fr.buccal).dot(fr.occlusal) > 0 ? 1 : -1;
  }
  return out;
}

}  // namespace orthoset
