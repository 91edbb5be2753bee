// CGAL's containers trip GCC's -Wnull-dereference in inlined header code (a false positive of its
// path analysis), so that warning is off for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wnull-dereference"
#endif
#include "orthoset/teeth/solid_check.hpp"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include "orthoset/mesh/topology.hpp"
#include "orthoset/teeth/cgal_surface.hpp"

namespace orthoset {

namespace PMP = CGAL::Polygon_mesh_processing;

std::vector<std::pair<int, int>> self_intersecting_faces(const Mesh& mesh) {
  detail::SurfaceMesh sm;
  std::vector<std::pair<int, int>> out;
  if (!detail::to_surface_mesh(mesh, sm)) return out;
  std::vector<std::pair<detail::SurfaceMesh::Face_index, detail::SurfaceMesh::Face_index>> pairs;
  PMP::self_intersections(faces(sm), sm, std::back_inserter(pairs));
  for (const auto& [a, b] : pairs) out.emplace_back(static_cast<int>(a.idx()), static_cast<int>(b.idx()));
  return out;
}

SolidCheck check_solid(const Mesh& mesh) {
  SolidCheck c;
  const ManifoldReport r = manifold_report(mesh);
  detail::SurfaceMesh sm;
  if (!r.is_manifold() || !detail::to_surface_mesh(mesh, sm)) return c;
  c.manifold = true;
  c.closed = CGAL::is_closed(sm);
  std::vector<std::pair<detail::SurfaceMesh::Face_index, detail::SurfaceMesh::Face_index>> pairs;
  PMP::self_intersections(faces(sm), sm, std::back_inserter(pairs));
  c.self_intersections = static_cast<int>(pairs.size());
  if (c.closed) {
    c.volume = PMP::volume(sm);
    c.outward = r.is_oriented() && c.volume > 0;
  }
  return c;
}

}  // namespace orthoset
