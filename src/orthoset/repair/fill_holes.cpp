#include "orthoset/repair/fill_holes.hpp"

// CGAL 5.5 templates trip GCC 12's -Wnull-dereference inside their own code (false positives).
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include "orthoset/mesh/topology.hpp"

namespace orthoset {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

struct PatchTriangle {
  int a, b, c;
  PatchTriangle(int a_, int b_, int c_) : a(a_), b(b_), c(c_) {}
};

}  // namespace

HoleFilling fill_small_holes(Mesh& mesh, double max_perimeter) {
  HoleFilling out;
  if (mesh.faces.empty()) return out;
  const MeshTopology topo(mesh);
  const auto loops = boundary_loops(mesh, topo);
  // The face across each directed boundary edge a->b gives CGAL the "third point" to avoid folds.
  std::unordered_map<long long, int> third;
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (!topo.is_boundary_edge(e)) continue;
    const Face& t = mesh.faces[static_cast<size_t>(topo.edge_faces(e)[0])];
    for (int k = 0; k < 3; ++k) {
      const long long key = static_cast<long long>(t[static_cast<size_t>(k)]) * mesh.num_vertices() +
                            t[static_cast<size_t>((k + 1) % 3)];
      third[key] = t[static_cast<size_t>((k + 2) % 3)];
    }
  }
  // Undirected edges present so far: a patch that would reuse one (a chord across the hole that
  // already exists elsewhere) would make it non-manifold and is rejected.
  auto edge_key = [&](int a, int b) {
    return static_cast<long long>(std::min(a, b)) * mesh.num_vertices() + std::max(a, b);
  };
  std::unordered_set<long long> edges;
  edges.reserve(static_cast<size_t>(topo.num_edges()) * 2);
  for (int e = 0; e < topo.num_edges(); ++e)
    edges.insert(edge_key(topo.edge_vertices(e)[0], topo.edge_vertices(e)[1]));
  std::vector<Face> added;
  for (const auto& loop : loops) {
    if (loop.size() < 3) continue;
    double perimeter = 0.0;
    for (size_t i = 0; i < loop.size(); ++i) {
      perimeter += (mesh.positions[static_cast<size_t>(loop[(i + 1) % loop.size()])] -
                    mesh.positions[static_cast<size_t>(loop[i])])
                       .norm();
    }
    if (max_perimeter <= 0.0 || perimeter > max_perimeter) {
      ++out.left_open;
      continue;
    }
    std::vector<Kernel::Point_3> points, thirds;
    for (size_t i = 0; i < loop.size(); ++i) {
      const Vec3& p = mesh.positions[static_cast<size_t>(loop[i])];
      points.emplace_back(p.x(), p.y(), p.z());
      const long long key =
          static_cast<long long>(loop[i]) * mesh.num_vertices() + loop[(i + 1) % loop.size()];
      const auto it = third.find(key);
      const Vec3& q = it != third.end() ? mesh.positions[static_cast<size_t>(it->second)] : p;
      thirds.emplace_back(q.x(), q.y(), q.z());
    }
    std::vector<PatchTriangle> patch;
    CGAL::Polygon_mesh_processing::triangulate_hole_polyline(points, thirds, std::back_inserter(patch));
    if (patch.empty()) {
      ++out.failed;
      continue;
    }
    // The loop runs like its faces (a->b); the patch must traverse each loop edge b->a.
    const int m = static_cast<int>(loop.size());
    std::vector<long long> chords;
    for (const PatchTriangle& t : patch) {
      const int c[3] = {t.a, t.b, t.c};
      for (int k = 0; k < 3; ++k) {
        const int i = c[k], j = c[(k + 1) % 3];
        if ((i + 1) % m == j || (j + 1) % m == i) continue;  // an edge of the loop itself
        chords.push_back(edge_key(loop[static_cast<size_t>(i)], loop[static_cast<size_t>(j)]));
      }
    }
    if (std::any_of(chords.begin(), chords.end(), [&](long long k) { return edges.count(k) > 0; })) {
      ++out.failed;
      continue;
    }
    edges.insert(chords.begin(), chords.end());
    bool same_direction = false;
    for (const PatchTriangle& t : patch) {
      const int c[3] = {t.a, t.b, t.c};
      for (int k = 0; k < 3; ++k) {
        if (c[(k + 1) % 3] == (c[k] + 1) % m) same_direction = true;
      }
    }
    for (const PatchTriangle& t : patch) {
      Face f{loop[static_cast<size_t>(t.a)], loop[static_cast<size_t>(t.b)], loop[static_cast<size_t>(t.c)]};
      if (same_direction) std::swap(f[1], f[2]);
      added.push_back(f);
    }
    ++out.filled;
    out.faces_added += static_cast<int>(patch.size());
  }
  mesh.faces.insert(mesh.faces.end(), added.begin(), added.end());
  return out;
}

}  // namespace orthoset
