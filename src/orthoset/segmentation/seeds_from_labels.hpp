// Seeds as a user would click them: one per labelled tooth, at its crown's most central vertex.
#pragma once

#include <span>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

struct LabelledSeed {
  int vertex = -1;  ///< the seed vertex
  int label = 0;    ///< the tooth's label (FDI)
};

/// For every label != 0 (ascending): the vertex of its largest connected piece that lies farthest, along
/// the surface (mm, Dijkstra over edges), from the piece's outline — the centre a user would click.
std::vector<LabelledSeed> central_vertices(const Mesh& mesh, const MeshTopology& topo,
                                           std::span<const int> labels);

}  // namespace orthoset
