// CGAL's containers trip GCC's -Wnull-dereference in inlined header code (a false positive of its
// path analysis), so that warning is off for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wnull-dereference"
#endif
// CGAL's fairing needs its Eigen support switched on before its headers.
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif
#include "orthoset/teeth/tooth_cap.hpp"

#include <fmt/core.h>

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <set>

#include "orthoset/mesh/error.hpp"
#include "orthoset/teeth/cgal_surface.hpp"
#include "orthoset/teeth/solid_check.hpp"

namespace orthoset {

namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

// The root-stub cap: rings of the margin loop shrunk toward the tooth's long axis and lowered along it,
// closed by one apex on the axis. Long axis: normal of the least-squares plane of the margin, pointing
// away from the crown. Built for margins so saddle-shaped that every hole filler cuts the crown: the
// stub leaves the margin downward, away from the crown, instead of spanning the opening.
ToothSolid stub_cap(const ToothPart& tooth, double depth) {
  const Mesh& crown = tooth.crown;
  std::vector<int> local(
      tooth.vertex_map.empty()
          ? 0
          : static_cast<size_t>(*std::max_element(tooth.vertex_map.begin(), tooth.vertex_map.end())) + 1,
      -1);
  for (size_t v = 0; v < tooth.vertex_map.size(); ++v)
    local[static_cast<size_t>(tooth.vertex_map[v])] = static_cast<int>(v);
  std::vector<int> loop;
  for (int v : tooth.margin) loop.push_back(local[static_cast<size_t>(v)]);
  Vec3 c = Vec3::Zero();
  for (int v : loop) c += crown.positions[static_cast<size_t>(v)];
  c /= static_cast<double>(loop.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int v : loop) {
    const Vec3 d = crown.positions[static_cast<size_t>(v)] - c;
    cov += d * d.transpose();
  }
  Vec3 axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  Vec3 crown_centre = Vec3::Zero();
  for (const Vec3& p : crown.positions) crown_centre += p;
  crown_centre /= static_cast<double>(crown.positions.size());
  if (axis.dot(crown_centre - c) > 0) axis = -axis;  // away from the crown: apical
  ToothSolid solid;
  solid.fdi = tooth.fdi;
  solid.crown_vertices = crown.num_vertices();
  solid.crown_faces = crown.num_faces();
  solid.mesh = crown;
  solid.mesh.colors.clear();
  solid.mesh.normals.clear();
  solid.cap = 4;
  constexpr int kRings = 4;
  std::vector<int> prev = loop;
  for (int r = 1; r <= kRings; ++r) {
    const double t = static_cast<double>(r) / (kRings + 1);
    std::vector<int> ring;
    for (int v : loop) {
      const Vec3& p = crown.positions[static_cast<size_t>(v)];
      const Vec3 radial = (p - c) - (p - c).dot(axis) * axis;
      const double shrink = std::sqrt(1.0 - t * t);  // a rounded stub: quarter ellipse in profile
      ring.push_back(solid.mesh.num_vertices());
      solid.mesh.positions.push_back(c + (p - c).dot(axis) * axis * (1 - t) + shrink * radial +
                                     t * depth * axis);
    }
    const size_t n = loop.size();
    for (size_t k = 0; k < n; ++k) {
      const int a = prev[k], b = prev[(k + 1) % n], a2 = ring[k], b2 = ring[(k + 1) % n];
      solid.mesh.faces.push_back({b, a, a2});
      solid.mesh.faces.push_back({b, a2, b2});
    }
    prev = std::move(ring);
  }
  const int apex = solid.mesh.num_vertices();
  solid.mesh.positions.push_back(c + depth * axis);
  for (size_t k = 0; k < prev.size(); ++k)
    solid.mesh.faces.push_back({prev[(k + 1) % prev.size()], prev[k], apex});
  return solid;
}

}  // namespace

ToothSolid shell_solid(const ToothPart& tooth, double thickness) {
  const Mesh& crown = tooth.crown;
  const int n = crown.num_vertices();
  std::vector<Vec3> normal(static_cast<size_t>(n), Vec3::Zero());
  for (const Face& f : crown.faces) {
    const Vec3& a = crown.positions[static_cast<size_t>(f[0])];
    const Vec3 fn = (crown.positions[static_cast<size_t>(f[1])] - a)
                        .cross(crown.positions[static_cast<size_t>(f[2])] - a);
    for (const int v : f) normal[static_cast<size_t>(v)] += fn;  // area-weighted
  }
  ToothSolid solid;
  solid.fdi = tooth.fdi;
  solid.crown_vertices = n;
  solid.crown_faces = crown.num_faces();
  solid.mesh = crown;
  solid.mesh.colors.clear();
  solid.mesh.normals.clear();
  solid.cap = 5;
  for (int v = 0; v < n; ++v) {
    const Vec3& nv = normal[static_cast<size_t>(v)];
    const double len = nv.norm();
    solid.mesh.positions.push_back(crown.positions[static_cast<size_t>(v)] -
                                   (len > 0 ? thickness / len : 0.0) * nv);
  }
  for (const Face& f : crown.faces) solid.mesh.faces.push_back({f[0] + n, f[2] + n, f[1] + n});
  // Boundary half-edges a -> b of the crown (no b -> a): the strip (b, a, a'), (b, a', b').
  std::set<std::pair<int, int>> half;
  for (const Face& f : crown.faces) {
    for (int k = 0; k < 3; ++k) half.emplace(f[static_cast<size_t>(k)], f[static_cast<size_t>((k + 1) % 3)]);
  }
  for (const auto& [a, b] : half) {
    if (half.count({b, a})) continue;
    solid.mesh.faces.push_back({b, a, a + n});
    solid.mesh.faces.push_back({b, a + n, b + n});
  }
  return solid;
}

ToothSolid close_tooth(const ToothPart& tooth, const CapOptions& options) {
  // Strategies, smoothest first; the first cap that does not cut through the crown wins.
  enum class Cap { kFaired, kMembrane, kRefined, kPlain };
  ToothSolid best;
  for (const Cap cap : {Cap::kFaired, Cap::kMembrane, Cap::kRefined, Cap::kPlain}) {
    detail::SurfaceMesh sm;
    if (!detail::to_surface_mesh(tooth.crown, sm)) {
      throw TopologyError(
          fmt::format("tooth {}: the crown is not a manifold surface and cannot be closed", tooth.fdi));
    }
    std::vector<detail::SurfaceMesh::Halfedge_index> borders;
    PMP::extract_boundary_cycles(sm, std::back_inserter(borders));
    if (borders.size() != 1) {
      throw TopologyError(
          fmt::format("tooth {}: the crown has {} openings, one expected", tooth.fdi, borders.size()));
    }
    std::vector<detail::SurfaceMesh::Face_index> new_faces;
    std::vector<detail::SurfaceMesh::Vertex_index> new_vertices;
    bool faired = false;
    const auto continuity = static_cast<unsigned>(cap == Cap::kFaired ? options.fairing_continuity : 0);
    if (cap == Cap::kFaired || cap == Cap::kMembrane) {
      faired = std::get<0>(PMP::triangulate_refine_and_fair_hole(
          sm, borders.front(), std::back_inserter(new_faces), std::back_inserter(new_vertices),
          CGAL::parameters::fairing_continuity(continuity)));
    } else if (cap == Cap::kRefined) {
      PMP::triangulate_and_refine_hole(sm, borders.front(), std::back_inserter(new_faces),
                                       std::back_inserter(new_vertices));
    } else {
      PMP::triangulate_hole(sm, borders.front(), std::back_inserter(new_faces));
    }
    if (new_faces.empty()) continue;
    ToothSolid solid;
    solid.fdi = tooth.fdi;
    solid.crown_vertices = tooth.crown.num_vertices();
    solid.crown_faces = tooth.crown.num_faces();
    solid.faired = faired && cap == Cap::kFaired;
    solid.mesh = detail::from_surface_mesh(sm);
    solid.cap = static_cast<int>(cap);
    if (PMP::does_self_intersect(sm)) {
      if (best.mesh.empty()) best = std::move(solid);
      continue;
    }
    return solid;
  }
  // Every hole filler crosses the crown: the root stub, deeper until it does not (or the smoothest).
  for (const double depth : {3.0, 5.0, 8.0}) {
    ToothSolid stub = stub_cap(tooth, depth);
    if (self_intersecting_faces(stub.mesh).empty()) return stub;
  }
  // A margin folded over itself: the inner shell, thinner until it does not cross the crown.
  for (const double thickness : {0.5, 0.3, 0.2, 0.1}) {
    ToothSolid shell = shell_solid(tooth, thickness);
    if (self_intersecting_faces(shell.mesh).empty()) return shell;
  }
  if (best.mesh.empty()) {
    throw TopologyError(fmt::format("tooth {}: CGAL could not triangulate the gingival opening", tooth.fdi));
  }
  return best;  // every cap intersects the crown: the smoothest one, check_solid() will say so
}

std::vector<ToothSolid> tooth_solids(const ArchParts& parts, const CapOptions& options) {
  std::vector<ToothSolid> out;
  out.reserve(parts.teeth.size());
  for (const auto& tooth : parts.teeth) out.push_back(close_tooth(tooth, options));
  return out;
}

}  // namespace orthoset
