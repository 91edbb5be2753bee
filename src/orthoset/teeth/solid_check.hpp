// Is a triangle mesh a printable solid? CGAL checks: closed, manifold, oriented, no self-intersection.
#pragma once

#include <utility>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct SolidCheck {
  bool manifold = false;       ///< every edge has 1 or 2 faces, every vertex one fan (CGAL accepts it)
  bool closed = false;         ///< no border edge (CGAL::is_closed)
  bool outward = false;        ///< consistently oriented with positive enclosed volume
  int self_intersections = 0;  ///< pairs of faces that intersect (other than at shared vertices/edges)
  double volume = 0.0;         ///< mm³ (only meaningful when closed)
  bool watertight() const noexcept { return manifold && closed && outward && self_intersections == 0; }
};

/// Runs the checks (CGAL Polygon Mesh Processing: is_closed, self_intersections, volume). A mesh CGAL
/// cannot build as a Surface_mesh is reported as not manifold and not checked further. O(F log F).
SolidCheck check_solid(const Mesh& mesh);

/// Pairs of intersecting faces (indices into mesh.faces), for the checks above and for tests that only
/// care about some faces (e.g. the gum). Empty when the mesh is not manifold.
std::vector<std::pair<int, int>> self_intersecting_faces(const Mesh& mesh);

}  // namespace orthoset
