// CGAL's containers trip GCC's -Wnull-dereference in inlined header code (a false positive of its
// path analysis), so that warning is off for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wnull-dereference"
#endif
#include "orthoset/gum/base.hpp"

#include <fmt/core.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <algorithm>
#include <limits>
#include <list>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  int nesting = -1;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

// Nesting levels of the faces (0 outside, 1 inside the polygon, ...), the classic flood fill.
void mark_domains(Cdt& cdt) {
  std::list<Cdt::Edge> border;
  auto fill = [&](Cdt::Face_handle start, int level) {
    std::list<Cdt::Face_handle> queue{start};
    while (!queue.empty()) {
      auto fh = queue.front();
      queue.pop_front();
      if (fh->info().nesting != -1) continue;
      fh->info().nesting = level;
      for (int i = 0; i < 3; ++i) {
        const Cdt::Edge e(fh, i);
        auto n = fh->neighbor(i);
        if (n->info().nesting == -1) {
          if (cdt.is_constrained(e)) {
            border.push_back(e);
          } else {
            queue.push_back(n);
          }
        }
      }
    }
  };
  fill(cdt.infinite_face(), 0);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    auto n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) fill(n, e.first->info().nesting + 1);
  }
}

}  // namespace

BasePlane base_plane(const Mesh& arch, const ArchParts& parts, const Vec3& occlusal,
                     const BaseOptions& options) {
  if (!(options.height > 0.0) || !(options.clearance > 0.0) || occlusal.norm() < 1e-12) {
    throw InvalidInput("flat base: height and clearance must be > 0 mm and the occlusal direction non-zero");
  }
  BasePlane plane;
  plane.up = occlusal.normalized();
  double lowest_margin = std::numeric_limits<double>::infinity();
  for (const auto& tooth : parts.teeth) {
    for (int v : tooth.margin)
      lowest_margin = std::min(lowest_margin, plane.up.dot(arch.positions[static_cast<size_t>(v)]));
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : arch.positions) lowest = std::min(lowest, plane.up.dot(p));
  if (!std::isfinite(lowest_margin)) lowest_margin = lowest;
  plane.offset = std::min(lowest_margin - options.height, lowest - options.clearance);
  plane.height = lowest_margin - plane.offset;
  return plane;
}

Mesh add_flat_base(const Mesh& surface, const BasePlane& plane) {
  const MeshTopology topo(surface);
  const auto loops = boundary_loops(surface, topo);
  if (loops.size() != 1) {
    throw TopologyError(
        fmt::format("flat base: the surface has {} border loops; a flat base needs exactly one "
                    "(fill the scan's holes first)",
                    loops.size()));
  }
  const std::vector<int>& loop = loops.front();
  const size_t n = loop.size();
  Mesh out = surface;
  const Vec3 up = plane.up.normalized();
  const int first = out.num_vertices();
  for (int v : loop) {
    const Vec3& p = surface.positions[static_cast<size_t>(v)];
    out.positions.push_back(p - (up.dot(p) - plane.offset) * up);
  }
  if (out.has_colors()) out.colors.resize(out.positions.size(), out.colors.back());
  if (out.has_normals()) out.normals.resize(out.positions.size(), -up);
  // Walls: the loop follows its faces' orientation (a -> b), so the wall runs b -> a.
  for (size_t k = 0; k < n; ++k) {
    const int a = loop[k], b = loop[(k + 1) % n];
    const int a2 = first + static_cast<int>(k), b2 = first + static_cast<int>((k + 1) % n);
    out.faces.push_back({b, a, a2});
    out.faces.push_back({b, a2, b2});
  }
  // Bottom: constrained Delaunay triangulation of the projected loop.
  const Vec3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles(n);
  try {
    for (size_t k = 0; k < n; ++k) {
      const Vec3& p = out.positions[static_cast<size_t>(first) + k];
      handles[k] = cdt.insert(K::Point_2(p.dot(e1), p.dot(e2)));
      handles[k]->info() = first + static_cast<int>(k);
    }
    for (size_t k = 0; k < n; ++k) cdt.insert_constraint(handles[k], handles[(k + 1) % n]);
  } catch (const std::exception&) {
    throw TopologyError(
        "flat base: the scan border seen along the occlusal axis crosses itself (an undercut); "
        "it cannot be extruded straight down to a flat base");
  }
  if (cdt.number_of_vertices() != n) {
    throw TopologyError("flat base: two border points project onto the same point of the base plane");
  }
  mark_domains(cdt);
  for (auto fh : cdt.finite_face_handles()) {
    if (fh->info().nesting % 2 != 1) continue;
    Face f{fh->vertex(0)->info(), fh->vertex(1)->info(), fh->vertex(2)->info()};
    const Vec3 nrm =
        (out.positions[static_cast<size_t>(f[1])] - out.positions[static_cast<size_t>(f[0])])
            .cross(out.positions[static_cast<size_t>(f[2])] - out.positions[static_cast<size_t>(f[0])]);
    if (nrm.dot(up) > 0) std::swap(f[1], f[2]);  // the bottom faces down
    out.faces.push_back(f);
  }
  return out;
}

}  // namespace orthoset
