// Face-level clean-up: degenerate and duplicate faces, small disconnected pieces ("debris").
// Vertices are left in place (call remove_unreferenced_vertices afterwards).
#pragma once

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct FaceCleanup {
  int degenerate_removed =
      0;  ///< faces with a repeated vertex or zero area (height < 1e-9 of the longest edge)
  int duplicate_removed = 0;  ///< faces over the same three vertices as an earlier face (either orientation)
};

/// Drops faces with a repeated vertex index or zero area, and every face whose vertex set repeats an
/// earlier face's (the first one is kept). Face order of the survivors is kept. O(F log F).
FaceCleanup remove_degenerate_and_duplicate_faces(Mesh& mesh);

struct DebrisOptions {
  double min_area = 0.0;  ///< mm²: components with a smaller surface area are removed
  int min_faces = 0;      ///< components with fewer faces are removed
};

struct DebrisRemoval {
  int components_removed = 0;
  int faces_removed = 0;
  double area_removed = 0.0;  ///< mm²
};

/// Removes connected components (faces sharing edges) below either threshold. The largest component
/// is always kept, so a small mesh is never erased entirely.
DebrisRemoval remove_small_components(Mesh& mesh, const DebrisOptions& options);

}  // namespace orthoset
