// CGAL's triangulation trips GCC's -Wnull-dereference and -Wmaybe-uninitialized in inlined header code (a
// false positive of its path analysis), so those warnings are off for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "orthoset/teeth/planar_triangulation.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <list>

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

// Nesting levels of the faces (0 outside, 1 inside a polygon, 2 in a hole, ...), the classic flood fill.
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

std::optional<std::vector<std::array<int, 3>>> triangulate_planar_loops(
    const std::vector<std::vector<Eigen::Vector2d>>& loops) {
  Cdt cdt;
  size_t points = 0;
  int next = 0;
  try {
    for (const auto& loop : loops) {
      const size_t n = loop.size();
      std::vector<Cdt::Vertex_handle> handles(n);
      for (size_t k = 0; k < n; ++k) {
        handles[k] = cdt.insert(K::Point_2(loop[k].x(), loop[k].y()));
        handles[k]->info() = next++;
      }
      for (size_t k = 0; k < n; ++k) cdt.insert_constraint(handles[k], handles[(k + 1) % n]);
      points += n;
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  // A crossing adds its intersection point, a repeated point merges: either changes the count.
  if (cdt.number_of_vertices() != points) return std::nullopt;
  mark_domains(cdt);
  std::vector<std::array<int, 3>> out;
  for (auto fh : cdt.finite_face_handles()) {
    if (fh->info().nesting % 2 != 1) continue;
    out.push_back({fh->vertex(0)->info(), fh->vertex(1)->info(), fh->vertex(2)->info()});  // CCW
  }
  return out;
}

}  // namespace orthoset
