// Repairing a scan's own gum self-intersections before a morph, without changing its connectivity.
//
// Real scans carry a few intersecting gum face pairs at rest (t3ds-013H18FF-upper: 5 pairs, all
// gum-gum, folds of the scanner's reconstruction), which make every stage model of the case fail the
// solid check whatever the teeth do. Remeshing them away (CGAL's experimental
// remove_self_intersections) would renumber vertices and drop labels; here the vertices of the
// intersecting gum faces are instead relaxed toward the mean of their neighbours (Jacobi steps, the
// region grown by one ring after every round that leaves an intersection), crowns, margins and the scan
// border untouched. The vertex count and every face stay, so labels and segmentation stay valid. Gum edges
// folded onto themselves (the normals of their two faces more than 150° apart: t3ds-013H18FF-upper has 9
// near 14's margin) are relaxed the same way: they do not intersect at rest, but a 2-3 mm move nearby made
// them (docs/gum.md).
#pragma once

#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct UntangleResult {
  int intersections_before = 0;  ///< intersecting face pairs involving a gum face, at the start
  int intersections_after = 0;   ///< the same at the end (0 = repaired)
  int folds_before = 0;    ///< gum edges whose two faces' normals are more than 150° apart (a crease folded
                           ///< onto itself, which the smallest deformation makes intersect), at the start
  int folds_after = 0;     ///< the same at the end
  int moved_vertices = 0;  ///< gum vertices relaxed
  double max_displacement = 0;  ///< mm, largest move of a relaxed vertex
};

/// Relaxes gum vertices of `arch` (in place) until no gum face intersects another face, for at most
/// `max_rounds` rounds. Throws InvalidInput when `parts` do not belong to `arch`. O(rounds F log F).
UntangleResult untangle_gum(Mesh& arch, const ArchParts& parts, int max_rounds = 30);

}  // namespace orthoset
