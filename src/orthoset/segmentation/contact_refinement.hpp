// Where two crowns touch: each vertex of the contact goes to the crown whose surface it continues.
//
// Between two crowns the groove is a crease narrower than an edge (the contact), and the concavity of the
// two vertex rows beside it, which the outline cut goes by, is about equal: which row a crown gets is
// close to chance. The two crowns' surfaces, though, meet at an angle there, so a contact vertex's normal is
// nearer the normals of its own crown's side than of the other's.
#pragma once

#include <span>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/region_growing.hpp"

namespace orthoset {

struct ContactOptions {
  int rings = 2;        ///< the neighbourhood whose normals stand for each crown's side (vertex rings)
  double margin = 0.1;  ///< cosine by which the other crown's side must be nearer (0..2; < 0 = off)
};

/// Every tooth vertex (label > 0) with a neighbour of another tooth takes that tooth's label when its
/// area-weighted normal is nearer, by more than `margin` in cosine, the mean normal of that tooth's
/// vertices within `rings` rings than the mean normal of its own tooth's vertices there. All vertices are
/// decided on the labels as given, then changed at once; seeds keep their label; gingiva (0) is never
/// involved. With a `region`, only its vertices are decided. Returns the vertices changed. Cost O(contact
/// vertices x ring size).
int refine_contacts(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                    std::vector<int>& labels, const ContactOptions& options = {},
                    std::span<const int> region = {});

}  // namespace orthoset
