// Tooth solids cut out of a labelled scan: the input of the collision queries until the segmentation
// delivers closed tooth solids (issue 5).
#pragma once

#include <map>
#include <span>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// One mesh per non-zero label: the faces of `scan` whose three vertices carry that label, with their
/// vertices compacted in first-use order (open crowns: faces across a label boundary are left out).
/// `labels` holds one label per vertex of `scan` (throws InvalidInput otherwise).
std::map<int, Mesh> cut_by_labels(const Mesh& scan, std::span<const int> labels);

}  // namespace orthoset
