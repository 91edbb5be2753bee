// Making a triangle soup a consistently oriented 2-manifold, with CGAL Polygon Mesh Processing's
// orient_polygon_soup (Guéziec et al. 2001 cutting): non-manifold edges and vertices are cut apart by
// duplicating their vertices, and faces are flipped so that each component agrees across its edges.
#pragma once

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct OrientResult {
  int faces_flipped = 0;        ///< faces whose orientation was reversed (net, after the choice below)
  int vertices_duplicated = 0;  ///< vertices added to cut non-manifold edges/vertices apart
  int components_reversed = 0;  ///< closed components turned outward (they enclosed a negative volume)
};

/// After CGAL has made each component consistent, each component keeps the orientation held by the
/// majority (by area) of its input faces, and a closed component is turned to enclose a positive
/// volume. Duplicated vertices copy the colour and normal of their original. O(F log F).
OrientResult orient_and_cut_non_manifold(Mesh& mesh);

}  // namespace orthoset
