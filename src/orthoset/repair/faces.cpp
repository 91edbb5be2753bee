#include "orthoset/repair/faces.hpp"

#include <algorithm>

#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {
namespace {

// Zero area up to rounding: the height over the longest edge is below 1e-9 of that edge's length.
bool is_zero_area(const Mesh& mesh, const Face& t) {
  const Vec3& a = mesh.positions[static_cast<size_t>(t[0])];
  const Vec3& b = mesh.positions[static_cast<size_t>(t[1])];
  const Vec3& c = mesh.positions[static_cast<size_t>(t[2])];
  const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  const double twice_area = (b - a).cross(c - a).norm();
  return twice_area <= 1e-9 * longest2;
}

}  // namespace

FaceCleanup remove_degenerate_and_duplicate_faces(Mesh& mesh) {
  FaceCleanup out;
  std::vector<char> keep(mesh.faces.size(), 1);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || is_zero_area(mesh, t)) {
      keep[f] = 0;
      ++out.degenerate_removed;
    }
  }
  std::vector<std::pair<Face, int>> sorted;
  sorted.reserve(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!keep[f]) continue;
    Face key = mesh.faces[f];
    std::sort(key.begin(), key.end());
    sorted.emplace_back(key, static_cast<int>(f));
  }
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].first == sorted[i - 1].first) {
      keep[static_cast<size_t>(sorted[i].second)] = 0;
      ++out.duplicate_removed;
    }
  }
  size_t w = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (keep[f]) mesh.faces[w++] = mesh.faces[f];
  }
  mesh.faces.resize(w);
  return out;
}

DebrisRemoval remove_small_components(Mesh& mesh, const DebrisOptions& options) {
  DebrisRemoval out;
  if (mesh.faces.empty() || (options.min_area <= 0.0 && options.min_faces <= 0)) return out;
  const MeshTopology topo(mesh);
  const Components comp = connected_components(topo);
  std::vector<double> area(static_cast<size_t>(comp.count), 0.0);
  std::vector<int> count(static_cast<size_t>(comp.count), 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const auto c = static_cast<size_t>(comp.face_component[static_cast<size_t>(f)]);
    area[c] += face_area(mesh, f);
    ++count[c];
  }
  // Keep the component of largest area too (component 0 has the most faces).
  const auto largest_area = static_cast<int>(std::max_element(area.begin(), area.end()) - area.begin());
  std::vector<char> drop(static_cast<size_t>(comp.count), 0);
  for (int c = 1; c < comp.count; ++c) {
    if (c == largest_area) continue;
    const auto i = static_cast<size_t>(c);
    if (area[i] < options.min_area || count[i] < options.min_faces) {
      drop[i] = 1;
      ++out.components_removed;
      out.faces_removed += count[i];
      out.area_removed += area[i];
    }
  }
  size_t w = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!drop[static_cast<size_t>(comp.face_component[f])]) mesh.faces[w++] = mesh.faces[f];
  }
  mesh.faces.resize(w);
  return out;
}

}  // namespace orthoset
