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

#include "orthoset/mesh/error.hpp"
#include "orthoset/teeth/cgal_surface.hpp"

namespace orthoset {

namespace PMP = CGAL::Polygon_mesh_processing;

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
