#include "orthoset/gum/morph_quality.hpp"

#include <algorithm>
#include <cmath>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {
namespace {

Vec3 raw_normal(std::span<const Vec3> p, const Face& f) {
  return (p[static_cast<size_t>(f[1])] - p[static_cast<size_t>(f[0])])
      .cross(p[static_cast<size_t>(f[2])] - p[static_cast<size_t>(f[0])]);
}

// Signed angle (radians) between the normals of faces f and g across edge (a, b) as traversed by f.
double dihedral(std::span<const Vec3> p, const Face& f, const Face& g, int a, int b) {
  const Vec3 n1 = raw_normal(p, f).normalized(), n2 = raw_normal(p, g).normalized();
  const Vec3 e = (p[static_cast<size_t>(b)] - p[static_cast<size_t>(a)]).normalized();
  return std::atan2(n1.cross(n2).dot(e), n1.dot(n2));
}

}  // namespace

MorphQuality morph_quality(const Mesh& arch, const ArchParts& parts, std::span<const Vec3> moved,
                           double interdental_distance) {
  if (moved.size() != arch.positions.size() || parts.face_label.size() != arch.faces.size()) {
    throw InvalidInput("morph quality: the moved positions or the segmentation do not match the arch");
  }
  const std::span<const Vec3> rest(arch.positions);
  const MeshTopology topo(arch);
  MorphQuality q;
  detail::MarginPoints margin = detail::margin_points(arch, parts);
  const std::vector<int> margin_tooth = std::move(margin.tooth);
  const detail::PointGrid margins(std::move(margin.position), interdental_distance);
  auto interdental = [&](const Face& f) {
    const Vec3 c = (rest[static_cast<size_t>(f[0])] + rest[static_cast<size_t>(f[1])] +
                    rest[static_cast<size_t>(f[2])]) /
                   3.0;
    int first = -1;
    bool two = false;
    margins.for_each_within(c, [&](int i, double) {
      const int t = margin_tooth[static_cast<size_t>(i)];
      if (first < 0)
        first = t;
      else if (t != first)
        two = true;
    });
    return two;
  };
  for (size_t f = 0; f < arch.faces.size(); ++f) {
    if (parts.face_label[f] != 0) continue;
    ++q.gum_faces;
    const Vec3 n0 = raw_normal(rest, arch.faces[f]), n1 = raw_normal(moved, arch.faces[f]);
    if (n0.dot(n1) < 0) {
      ++q.flipped_faces;
      const Face& fv = arch.faces[f];
      bool bridge = true;
      for (int v : fv) bridge = bridge && parts.vertex_tooth[static_cast<size_t>(v)] >= 0;
      q.flipped_bridge_faces += bridge;
      q.flipped_interdental_faces += interdental(fv);
    }
    if (n1.norm() < 0.01 * n0.norm()) ++q.collapsed_faces;
  }
  std::vector<double> changes;
  for (int e = 0; e < topo.num_edges(); ++e) {
    const auto ef = topo.edge_faces(e);
    bool gum = false;
    for (int f : ef) gum = gum || parts.face_label[static_cast<size_t>(f)] == 0;
    if (!gum) continue;
    const auto [a, b] = topo.edge_vertices(e);
    const double l0 = (rest[static_cast<size_t>(a)] - rest[static_cast<size_t>(b)]).norm();
    const double l1 = (moved[static_cast<size_t>(a)] - moved[static_cast<size_t>(b)]).norm();
    if (l0 > 0) {
      q.max_stretch = std::max(q.max_stretch, l1 / l0);
      q.min_stretch = std::min(q.min_stretch, l1 / l0);
    }
    if (ef.size() != 2) continue;
    const Face& f = arch.faces[static_cast<size_t>(ef[0])];
    const Face& g = arch.faces[static_cast<size_t>(ef[1])];
    // Orientation of the edge as traversed by f.
    int ea = a, eb = b;
    for (int k = 0; k < 3; ++k) {
      if (f[static_cast<size_t>(k)] == b && f[static_cast<size_t>((k + 1) % 3)] == a) std::swap(ea, eb);
    }
    double d = std::abs(dihedral(moved, f, g, ea, eb) - dihedral(rest, f, g, ea, eb));
    if (d > M_PI) d = 2 * M_PI - d;
    if (std::isfinite(d)) changes.push_back(d * 180.0 / M_PI);
  }
  if (!changes.empty()) {
    std::sort(changes.begin(), changes.end());
    q.max_dihedral_change_deg = changes.back();
    q.p99_dihedral_change_deg = changes[static_cast<size_t>(0.99 * static_cast<double>(changes.size() - 1))];
  }
  for (int v : parts.gum_vertex_map) {
    if (parts.is_margin[static_cast<size_t>(v)]) continue;
    q.max_gum_displacement = std::max(q.max_gum_displacement,
                                      (moved[static_cast<size_t>(v)] - rest[static_cast<size_t>(v)]).norm());
  }
  return q;
}

}  // namespace orthoset
