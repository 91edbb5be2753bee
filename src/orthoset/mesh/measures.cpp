#include "orthoset/mesh/measures.hpp"

namespace orthoset {
namespace {
const Vec3& P(const Mesh& m, int v) {
  return m.positions[static_cast<size_t>(v)];
}
}  // namespace

BoundingBox bounding_box(const Mesh& mesh) {
  BoundingBox box;
  for (const Vec3& p : mesh.positions) box.extend(p);
  return box;
}

double face_area(const Mesh& mesh, int f) {
  const Face& t = mesh.faces[static_cast<size_t>(f)];
  return 0.5 * (P(mesh, t[1]) - P(mesh, t[0])).cross(P(mesh, t[2]) - P(mesh, t[0])).norm();
}

double surface_area(const Mesh& mesh) {
  double a = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f) a += face_area(mesh, f);
  return a;
}

double enclosed_volume(const Mesh& mesh) {
  // Relative to the bounding-box centre for numerical stability far from the origin.
  const Vec3 c = bounding_box(mesh).center();
  double v = 0.0;
  for (const Face& t : mesh.faces) {
    v += (P(mesh, t[0]) - c).dot((P(mesh, t[1]) - c).cross(P(mesh, t[2]) - c));
  }
  return v / 6.0;
}

Vec3 face_normal(const Mesh& mesh, int f) {
  const Face& t = mesh.faces[static_cast<size_t>(f)];
  const Vec3 n = (P(mesh, t[1]) - P(mesh, t[0])).cross(P(mesh, t[2]) - P(mesh, t[0]));
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

std::vector<Vec3> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.positions.size(), Vec3::Zero());
  for (const Face& t : mesh.faces) {
    const Vec3 fn = (P(mesh, t[1]) - P(mesh, t[0])).cross(P(mesh, t[2]) - P(mesh, t[0]));  // 2·area·normal
    for (int v : t) n[static_cast<size_t>(v)] += fn;
  }
  for (Vec3& x : n) {
    const double len = x.norm();
    if (len > 0.0) x /= len;
  }
  return n;
}

double mean_edge_length(const Mesh& mesh) {
  if (mesh.faces.empty()) return 0.0;
  double sum = 0.0;
  for (const Face& t : mesh.faces) {
    for (int k = 0; k < 3; ++k)
      sum += (P(mesh, t[static_cast<size_t>((k + 1) % 3)]) - P(mesh, t[static_cast<size_t>(k)])).norm();
  }
  return sum / (3.0 * static_cast<double>(mesh.faces.size()));
}

}  // namespace orthoset
