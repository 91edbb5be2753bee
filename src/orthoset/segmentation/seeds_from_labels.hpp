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

/// The same on a scan as stored (seeded mode's seeds from a label file, `--seeds-from-labels`): vertices
/// at identical positions are welded first (weld_duplicate_vertices), so a seam is no outline, each
/// welded vertex taking the label most of its copies carry (a tie: the smallest). Seeds are input
/// vertices (the first copy of the central vertex that carries its label). On a seamless mesh equal to
/// central_vertices. The alsh scans' seams split crowns (docs/segmentation.md, "Seeded misses, round 17
/// (seg17c)"): there central_vertices gives the middle of the largest piece, often on one cusp.
std::vector<LabelledSeed> seeds_from_labels(const Mesh& mesh, std::span<const int> labels);

}  // namespace orthoset
