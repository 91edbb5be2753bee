// Welding a labelled scan before tooth extraction: some scans (the 11 `alsh` scans of
// ../shared/data/scans) store every seam twice, as unwelded duplicate vertices, so their crowns look
// like many open patches and extract_parts() refuses them. Welding merges the duplicates
// (segmentation/welding.hpp) and carries the per-vertex labels over.
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct WeldedArch {
  Mesh mesh;                   ///< duplicates merged (colours and normals dropped)
  std::vector<int> labels;     ///< one FDI label per welded vertex (0 = gum)
  std::vector<int> to_welded;  ///< input vertex -> welded vertex
  int merged = 0;              ///< input vertices merged into another
  int conflicts = 0;           ///< welded vertices whose duplicates carried two different teeth (made gum)
};

/// Merges duplicate vertices; a welded vertex takes the tooth label of its duplicates (the seam copies of
/// a crown and of the gum: the tooth wins, the vertex is the margin), or 0 (gum) when two teeth meet. Throws
/// InvalidInput when the label count differs from the vertex count. O(V log V).
WeldedArch weld_labelled_arch(const Mesh& mesh, const std::vector<int>& vertex_labels);

}  // namespace orthoset
