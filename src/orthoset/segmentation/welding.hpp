// Welding of vertices at identical positions before segmentation.
//
// Some scans store seams: two vertices at exactly the same position, each used by the faces of one side
// (shared/data: alsh-*). The surface is then cut there: the flood cannot cross, the seam looks like a scan
// border. Segmentation works on the welded mesh and maps the result back to the input's vertices.
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct WeldedMesh {
  Mesh mesh;                   ///< duplicates merged; faces that collapse are dropped
  std::vector<int> to_welded;  ///< input vertex -> welded vertex
  int merged = 0;              ///< input vertices merged into another
};

/// O(V log V). Colours and normals are not carried over.
WeldedMesh weld_duplicate_vertices(const Mesh& mesh);

/// Per-input-vertex values from per-welded-vertex values.
std::vector<int> unweld(const std::vector<int>& welded_values, const std::vector<int>& to_welded);

/// `to_welded`, except that each copy of a seam (an input vertex merged with others) maps to a welded vertex
/// carrying the value that most of its own faces carry, so that `unweld` through it gives each side of a seam
/// its side's label. A face carries the value of its vertices off any seam (they lie on the face's side; none
/// where they differ), or, with all three on seams, the value at least two of them hold (none where all three
/// differ); a copy keeps its welded vertex where that value wins or ties, or where none of its faces votes.
/// The labelled seams of the `alsh` scans are made this way: a vertex's label is the majority of its faces'
/// (shared/data/README.md), so the copy used by a crown's faces is crown and the gum's copy gum.
/// O(V + F).
std::vector<int> to_welded_by_faces(const std::vector<int>& welded_values, const std::vector<int>& to_welded,
                                    const Mesh& input);

}  // namespace orthoset
