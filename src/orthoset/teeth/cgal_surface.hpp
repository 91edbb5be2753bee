// Internal: Mesh <-> CGAL::Surface_mesh (Epick) conversion for the teeth and gum modules.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset::detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

/// Vertex i of the mesh becomes vertex i of the Surface_mesh, face f its face f. Returns false when a
/// face cannot be added (non-manifold); `sm` is then incomplete.
inline bool to_surface_mesh(const Mesh& mesh, SurfaceMesh& sm) {
  sm.clear();
  for (const Vec3& p : mesh.positions) sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
  for (const Face& f : mesh.faces) {
    const auto face = sm.add_face(SurfaceMesh::Vertex_index(static_cast<unsigned>(f[0])),
                                  SurfaceMesh::Vertex_index(static_cast<unsigned>(f[1])),
                                  SurfaceMesh::Vertex_index(static_cast<unsigned>(f[2])));
    if (face == SurfaceMesh::null_face()) return false;
  }
  return true;
}

/// Back to a Mesh (vertex and face indices as in the Surface_mesh, which has no removed elements).
inline Mesh from_surface_mesh(const SurfaceMesh& sm) {
  Mesh m;
  m.positions.reserve(sm.number_of_vertices());
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    m.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    Face face{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) face[static_cast<size_t>(k)] = static_cast<int>(v.idx());
      ++k;
    }
    if (k == 3) m.faces.push_back(face);
  }
  return m;
}

}  // namespace orthoset::detail
