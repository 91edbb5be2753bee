#include "orthoset/repair/orient.hpp"

// CGAL 5.5 templates trip GCC 12's -Wnull-dereference inside their own code (false positives).
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>

#include <unordered_map>

#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// CGAL copies the visitor, so it only holds a pointer to where we record what it did.
struct DuplicationRecorder : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  std::unordered_map<size_t, size_t>* original_of = nullptr;  // new vertex -> the vertex it copies
  void duplicated_vertex(size_t original, size_t copy) { (*original_of)[copy] = original; }
};

}  // namespace

OrientResult orient_and_cut_non_manifold(Mesh& mesh) {
  OrientResult out;
  if (mesh.faces.empty()) return out;
  const size_t n0 = mesh.positions.size();
  std::vector<Kernel::Point_3> points;
  points.reserve(n0);
  for (const Vec3& p : mesh.positions) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<size_t>> polygons;
  polygons.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces) {
    polygons.push_back({static_cast<size_t>(f[0]), static_cast<size_t>(f[1]), static_cast<size_t>(f[2])});
  }
  std::unordered_map<size_t, size_t> original_of;
  DuplicationRecorder recorder;
  recorder.original_of = &original_of;
  CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(recorder));
  auto root = [&](size_t v) {
    for (auto it = original_of.find(v); it != original_of.end(); it = original_of.find(v)) v = it->second;
    return v;
  };
  // New vertices copy their original's attributes.
  out.vertices_duplicated = static_cast<int>(points.size() - n0);
  for (size_t v = n0; v < points.size(); ++v) {
    const size_t o = root(v);
    mesh.positions.push_back(mesh.positions[o]);
    if (mesh.has_colors()) mesh.colors.push_back(mesh.colors[o]);
    if (mesh.has_normals()) mesh.normals.push_back(mesh.normals[o]);
  }
  // Which faces did CGAL reverse? Compare cyclic orders over the original vertex ids.
  std::vector<char> reversed(mesh.faces.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face before = mesh.faces[f];
    const auto& poly = polygons[f];
    const Face after{static_cast<int>(poly[0]), static_cast<int>(poly[1]), static_cast<int>(poly[2])};
    int k = 0;
    while (k < 3 && static_cast<int>(root(poly[static_cast<size_t>(k)])) != before[0]) ++k;
    const auto next = static_cast<int>(root(poly[static_cast<size_t>((k + 1) % 3)]));
    reversed[f] = next != before[1];
    mesh.faces[f] = after;
  }
  // Per component: keep the majority orientation of the input, then turn closed ones outward.
  const MeshTopology topo(mesh);
  const Components comp = connected_components(topo);
  std::vector<double> area_reversed(static_cast<size_t>(comp.count), 0.0), area_total(area_reversed);
  std::vector<double> volume(area_reversed);
  std::vector<char> closed(static_cast<size_t>(comp.count), 1);
  const Vec3 c = bounding_box(mesh).center();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto ci = static_cast<size_t>(comp.face_component[static_cast<size_t>(f)]);
    const double a = face_area(mesh, f);
    area_total[ci] += a;
    if (reversed[static_cast<size_t>(f)]) area_reversed[ci] += a;
    const Face& t = mesh.faces[static_cast<size_t>(f)];
    const Vec3 p0 = mesh.positions[static_cast<size_t>(t[0])] - c,
               p1 = mesh.positions[static_cast<size_t>(t[1])] - c,
               p2 = mesh.positions[static_cast<size_t>(t[2])] - c;
    volume[ci] += p0.dot(p1.cross(p2)) / 6.0;
    for (int k = 0; k < 3; ++k) {
      if (topo.is_boundary_edge(topo.face_edge(f, k))) closed[ci] = 0;
    }
  }
  std::vector<char> flip(static_cast<size_t>(comp.count), 0);
  for (size_t ci = 0; ci < flip.size(); ++ci) {
    const bool majority_reversed = area_reversed[ci] > 0.5 * area_total[ci];
    const double vol = majority_reversed ? -volume[ci] : volume[ci];  // volume after the majority choice
    flip[ci] = majority_reversed;
    if (closed[ci] && vol < 0.0) {
      flip[ci] = !flip[ci];
      ++out.components_reversed;
    }
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (flip[static_cast<size_t>(comp.face_component[f])]) {
      std::swap(mesh.faces[f][1], mesh.faces[f][2]);
      reversed[f] = !reversed[f];
    }
    out.faces_flipped += reversed[f];
  }
  return out;
}

}  // namespace orthoset
