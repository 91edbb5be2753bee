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

}  // namespace orthoset
