// Teeth as solids: each crown closed by a smooth cap across its gingival opening (the hidden part).
//
// The cap is CGAL's triangulate_refine_and_fair_hole over the margin loop: a minimal triangulation of
// the opening, refined to the density of the crown, then faired (the cap minimises the discrete
// Laplacian energy of order `fairing_continuity`, so with 1 it leaves the crown tangentially and closes
// like a short root stub rather than a flat lid). The crown vertices keep their indices: vertex i < the
// crown's vertex count of the solid is crown vertex i (and `ToothPart::vertex_map` maps it into the
// arch); cap vertices follow. When the faired cap would cut through the crown (a strongly saddle-shaped
// margin), the next smoother-to-plainer cap is tried: C0 fairing, refinement only, plain triangulation,
// and last a root stub (rings of the margin shrunk toward and lowered along the margin plane's normal,
// closed by an apex 3, 5 or 8 mm apical of the margin). Last, for a margin loop that folds over itself so
// that no surface spanning it misses the crown (tooth 25 of t3ds-3SVY023X-upper, squeezed between 24 and
// 26: the interdental gum runs up to 0.7 mm below its cusp on both sides), an inner shell: the crown offset
// 0.5, 0.3, 0.2 or 0.1 mm inward, faces reversed, joined to the margin by one strip of faces. Such a solid
// is watertight but hollow (its volume is the shell's).
#pragma once

#include <vector>

#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct CapOptions {
  int fairing_continuity = 1;  ///< 0 = C0 (membrane), 1 = C1 (tangent to the crown), 2 = C2
};

struct ToothSolid {
  int fdi = 0;
  Mesh mesh;               ///< closed, outward: crown vertices first, then cap vertices
  int crown_vertices = 0;  ///< the first crown_vertices vertices are the crown's, in crown order
  int crown_faces = 0;     ///< the first crown_faces faces are the crown's
  bool faired = false;     ///< the cap is the faired one of `fairing_continuity`
  /// Which cap closed the crown: 0 faired (C1 by default), 1 faired C0 (membrane), 2 refined but not
  /// faired, 3 plain minimal triangulation, 4 root stub, 5 inner shell. The smoothest cap that does not
  /// intersect the crown is kept (a faired cap can bulge through a crown whose opening is strongly
  /// saddle-shaped).
  int cap = 0;
};

/// Closes one crown. Throws TopologyError when the crown does not have exactly one boundary loop or
/// CGAL cannot fill it.
ToothSolid close_tooth(const ToothPart& tooth, const CapOptions& options = {});

/// The inner-shell solid (close_tooth's last cap, `cap` = 5): the crown, its copy offset `thickness` (mm)
/// against the outward area-weighted vertex normals with faces reversed, and one strip of faces from the
/// margin to the copy's margin. Closed and outward for any crown with one boundary loop; free of
/// self-intersection when `thickness` is below the crown's local feature size (close_tooth checks).
ToothSolid shell_solid(const ToothPart& tooth, double thickness);

/// Every tooth of the arch, in ArchParts order.
std::vector<ToothSolid> tooth_solids(const ArchParts& parts, const CapOptions& options = {});

}  // namespace orthoset
