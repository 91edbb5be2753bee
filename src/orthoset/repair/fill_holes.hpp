// Closing small holes of a scan with CGAL Polygon Mesh Processing's triangulate_hole_polyline
// (Liepa 2003: minimum-weight triangulation over the Delaunay search space, no new vertices).
#pragma once

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct HoleFilling {
  int filled = 0;     ///< holes closed
  int left_open = 0;  ///< boundary loops longer than the limit (e.g. a scan's outer border)
  int failed = 0;     ///< small holes CGAL found no triangulation for
  int faces_added = 0;
};

/// Fills every boundary loop whose length (perimeter, mm) is at most `max_perimeter`, with triangles
/// oriented like the surrounding faces. Expects a consistently oriented manifold (run
/// orient_and_cut_non_manifold first). Adds no vertices and never creates a non-manifold edge (a
/// patch whose inner edge already exists elsewhere is rejected). 0 fills nothing.
HoleFilling fill_small_holes(Mesh& mesh, double max_perimeter);

}  // namespace orthoset
