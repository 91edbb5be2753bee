// Vertex-level clean-up: merging duplicate vertices and dropping vertices no face uses.
// Both keep per-vertex colours and normals in step (the surviving vertex keeps its own attributes).
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// Merges vertices closer than `tolerance` (mm; 0 merges only exactly equal positions) with
/// io/weld.hpp's weld_vertices (greedy in index order: each vertex joins the first kept one within
/// tolerance), rewrites the faces and drops the merged vertices. Faces that collapse stay (see
/// faces.hpp). Returns how many vertices were removed. Expected O(V). Throws InvalidInput for a negative
/// or non-finite tolerance.
int merge_duplicate_vertices(Mesh& mesh, double tolerance = 0.0);

/// Removes vertices referenced by no face; returns how many. O(V + F).
int remove_unreferenced_vertices(Mesh& mesh);

/// Keeps the vertices listed in `old_of_new` (new vertex i = old vertex old_of_new[i]) with their
/// colours and normals; faces must already index the new numbering.
void select_vertices(Mesh& mesh, const std::vector<int>& old_of_new);

}  // namespace orthoset
