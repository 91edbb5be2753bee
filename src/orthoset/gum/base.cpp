// CGAL's containers trip GCC's -Wnull-dereference (and Polygon_2::is_simple -Wmaybe-uninitialized) in inlined
// header code (a false positive of its path analysis), so that warning is off for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "orthoset/gum/base.hpp"

#include <fmt/core.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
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

// The border loop seen along the occlusal axis (coordinates along e1, e2), smoothed in the plane
// (umbrella steps; a few suffice for local folds) until it is a simple polygon; *rounds gets the steps.
std::vector<K::Point_2> simple_outline(const Mesh& surface, const std::vector<int>& loop, const Vec3& e1,
                                       const Vec3& e2, int* rounds) {
  const size_t n = loop.size();
  std::vector<K::Point_2> outline(n);
  for (size_t k = 0; k < n; ++k) {
    const Vec3& p = surface.positions[static_cast<size_t>(loop[k])];
    outline[k] = K::Point_2(p.dot(e1), p.dot(e2));
  }
  auto simple = [&] {
    const CGAL::Polygon_2<K> poly(outline.begin(), outline.end());
    return poly.is_simple();
  };
  int round = 0;
  for (; round < 200 && !simple(); ++round) {
    std::vector<K::Point_2> next(n);
    for (size_t k = 0; k < n; ++k) {
      const K::Point_2& a = outline[(k + n - 1) % n];
      const K::Point_2& b = outline[k];
      const K::Point_2& c = outline[(k + 1) % n];
      next[k] = K::Point_2(0.5 * b.x() + 0.25 * (a.x() + c.x()), 0.5 * b.y() + 0.25 * (a.y() + c.y()));
    }
    outline = std::move(next);
  }
  if (!simple()) {
    throw TopologyError(
        "flat base: the scan border seen along the occlusal axis crosses itself (an undercut) and "
        "smoothing did not untangle it; it cannot be extruded down to a flat base");
  }
  if (rounds) *rounds = round;
  return outline;
}

const std::vector<int>& single_loop(const std::vector<std::vector<int>>& loops) {
  if (loops.size() != 1) {
    throw TopologyError(
        fmt::format("flat base: the surface has {} border loops; a flat base needs exactly one "
                    "(fill the scan's holes first)",
                    loops.size()));
  }
  return loops.front();
}

}  // namespace

BorderPreparation prepare_border_for_base(Mesh& arch, const ArchParts& parts, const Vec3& up_in, int rings) {
  if (parts.vertex_tooth.size() != arch.positions.size() || up_in.norm() < 1e-12) {
    throw InvalidInput("flat base: the segmentation does not belong to this arch, or no direction");
  }
  const Vec3 up = up_in.normalized();
  const Vec3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  const MeshTopology topo(arch);
  const std::vector<int> loop = single_loop(boundary_loops(arch, topo));
  BorderPreparation r;
  const std::vector<K::Point_2> outline = simple_outline(arch, loop, e1, e2, &r.smoothing_rounds);
  if (r.smoothing_rounds == 0) return r;
  const std::vector<Vec3> rest = arch.positions;
  // Rings of gum inward from the border (BFS over gum vertices).
  const size_t nv = arch.positions.size();
  std::vector<int> depth(nv, -1);
  std::vector<int> front;
  for (size_t k = 0; k < loop.size(); ++k) {
    const auto v = static_cast<size_t>(loop[k]);
    if (parts.vertex_tooth[v] >= 0) continue;
    depth[v] = 0;
    front.push_back(loop[k]);
    const Vec3& p = arch.positions[v];
    arch.positions[v] = p - p.dot(e1) * e1 - p.dot(e2) * e2 + outline[k].x() * e1 + outline[k].y() * e2;
  }
  std::vector<int> region;
  for (int d = 1; d <= rings && !front.empty(); ++d) {
    std::vector<int> next;
    for (int v : front) {
      for (int w : topo.vertex_neighbors(v)) {
        if (depth[static_cast<size_t>(w)] >= 0 || parts.vertex_tooth[static_cast<size_t>(w)] >= 0) continue;
        depth[static_cast<size_t>(w)] = d;
        next.push_back(w);
        region.push_back(w);
      }
    }
    front = std::move(next);
  }
  for (int step = 0; step < 20; ++step) {
    std::vector<Vec3> moved = arch.positions;
    for (int v : region) {
      const auto nb = topo.vertex_neighbors(v);
      Vec3 mean = Vec3::Zero();
      for (int w : nb) mean += arch.positions[static_cast<size_t>(w)];
      mean /= static_cast<double>(nb.size());
      const Vec3 d = mean - arch.positions[static_cast<size_t>(v)];
      moved[static_cast<size_t>(v)] += d - d.dot(up) * up;  // sideways only: heights kept
    }
    arch.positions = std::move(moved);
  }
  for (size_t v = 0; v < nv; ++v) {
    const double d = (arch.positions[v] - rest[v]).norm();
    if (d > 0) {
      ++r.moved_vertices;
      r.max_displacement = std::max(r.max_displacement, d);
    }
  }
  return r;
}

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
  const std::vector<int>& loop = single_loop(loops);
  const size_t n = loop.size();
  Mesh out = surface;
  const Vec3 up = plane.up.normalized();
  const Vec3 e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  // The bottom outline: the border seen along the occlusal axis. A scan border that folds under itself
  // (an undercut, or two border points above each other) is not a simple polygon there; it is smoothed
  // in the plane (umbrella steps; a few suffice for local folds) until it is.
  std::vector<K::Point_2> outline = simple_outline(surface, loop, e1, e2, nullptr);
  // Walls in three bands: border -> 0.3 mm below it -> 0.3 mm above the bottom -> bottom. The middle band
  // touches only wall faces, so its vertex normals are horizontal and the wall shades evenly (with two
  // rings the normals averaged with the gum above and the bottom below gave stripes).
  constexpr double kBand = 0.3;  // mm; every border point lies >= clearance (> 2 kBand) above the plane
  const int first = out.num_vertices();
  for (size_t k = 0; k < n; ++k) {
    const Vec3& p = surface.positions[static_cast<size_t>(loop[k])];
    out.positions.push_back(p - kBand * up);
  }
  for (size_t k = 0; k < n; ++k) {
    out.positions.push_back(outline[k].x() * e1 + outline[k].y() * e2 + (plane.offset + kBand) * up);
  }
  for (size_t k = 0; k < n; ++k) {
    out.positions.push_back(outline[k].x() * e1 + outline[k].y() * e2 + plane.offset * up);
  }
  if (out.has_colors()) out.colors.resize(out.positions.size(), out.colors.back());
  out.normals.clear();  // the new vertices have none; consumers recompute them from the faces
  // Walls: the loop follows its faces' orientation (a -> b), so each band runs b -> a.
  auto ring = [&](int r, size_t k) { return first + r * static_cast<int>(n) + static_cast<int>(k % n); };
  for (size_t k = 0; k < n; ++k) {
    const int a = loop[k], b = loop[(k + 1) % n];
    out.faces.push_back({b, a, ring(0, k)});
    out.faces.push_back({b, ring(0, k), ring(0, k + 1)});
    for (int r = 0; r < 2; ++r) {
      out.faces.push_back({ring(r, k + 1), ring(r, k), ring(r + 1, k)});
      out.faces.push_back({ring(r, k + 1), ring(r + 1, k), ring(r + 1, k + 1)});
    }
  }
  const int bottom = first + 2 * static_cast<int>(n);
  // Bottom: constrained Delaunay triangulation of the outline.
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles(n);
  try {
    for (size_t k = 0; k < n; ++k) {
      handles[k] = cdt.insert(outline[k]);
      handles[k]->info() = bottom + static_cast<int>(k);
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
