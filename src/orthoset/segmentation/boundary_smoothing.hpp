// Clean-up of a grown labelling so that each tooth outline is one clean closed loop.
//
// 1. Islands: every connected piece of a label that holds none of that label's seeds is handed to the
//    label that surrounds it most (repeated until stable), so each tooth is one connected patch and the
//    gingiva has no specks inside a crown.
// 2. Smoothing: a vertex whose neighbours are in strict majority of another label takes that label
//    (`iterations` sweeps; seeds never change). This straightens the one-vertex zigzags the watershed
//    leaves along a groove without moving the outline off the groove.
#pragma once

#include <span>
#include <vector>

#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/region_growing.hpp"

namespace orthoset {

struct SmoothingOptions {
  int iterations = 2;  ///< majority sweeps
  int band_rings = 2;  ///< outline refinement: vertex rings on each side of an outline re-flooded (0 = off)
  /// A tooth the refinement would shrink below this share of its vertices keeps its outline.
  double min_kept = 0.7;
};

/// Outline refinement: the vertices within `band_rings` rings of an outline between two labels are
/// flooded again from the band's edges (level 0, no tooth size terms), so that where the outline settles
/// depends on the groove under it only, not on the barriers a tooth's flood crossed on its way there.
/// `growing` gives the level step and the ridge rule. Seeds keep their label. With a `region`, only
/// outlines inside it are refined. Cost O(band log band + V).
void refine_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                     std::span<const Seed> seeds, std::vector<int>& labels, const GrowingOptions& growing,
                     const SmoothingOptions& options = {}, std::span<const int> region = {});

/// Cleans `labels` in place (one label per vertex, -1 = unreached, which is treated as gingiva 0).
/// With a `region` (the vertices an incremental update changed, plus a margin), only the pieces touching
/// it are checked for a seed and only its vertices are swept, so the cost follows the change, not the mesh
/// (islands are found from their region vertices, so a change must lie inside the region).
void clean_labels(const MeshTopology& topo, std::span<const Seed> seeds, std::vector<int>& labels,
                  const SmoothingOptions& options = {}, std::span<const int> region = {});

}  // namespace orthoset
