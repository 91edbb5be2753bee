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
  /// mm: settle_contacts_on_planes fits each crown's plane to its vertices within this distance of the
  /// contact vertex (0 = off). 0.9 mm: three rings of a 100k-vertex synthetic arch (0.29 mm edges).
  double plane_radius = 0.9;
  /// settle_contacts_on_planes acts only where the two crowns' mean normals there have a cosine at most
  /// this: their faces face each other across the contact (a slot narrower than 90 degrees), as between
  /// touching crowns generated or scanned in full. Where they do not (the shallow notch of a decimated
  /// scan's interproximal bridge), which plane a vertex lies on says little. seg14a: run on the 157 labelled
  /// 16k scans too (where it is not called), it cost automatic mode 0.9235 -> 0.9138 without this
  /// condition, 0.9197 with it (docs/segmentation.md, "Outline precision, round 14 (seg14a)").
  double plane_max_cosine = 0.0;
  /// mm: on a mesh whose median edge is under this (0 = never), smooth_outlines fits the planes over
  /// plane_fine_radius instead of plane_radius and repeats settle_contacts_on_planes until it changes
  /// nothing, at most plane_sweeps times (later sweeps decide only the vertices next to a change). One
  /// call moves a contact line by one row; where two crowns meet at a flat contact point (no crease for the
  /// cut to follow: rotated premolars) the cut can leave the line two or three rows into one crown over
  /// 2-3 mm, and at 0.29 mm edges that takes several sweeps, each fit reaching past those rows to the
  /// crown's own surface (1.2 mm: four rings). seg16a: 100k upper seed 7 0.9765 -> 0.9782 (its 15 -> 14
  /// block of 21 vertices goes back), 50k seed 18 0.9764 -> 0.9780. Not at the labelled scans' 0.61-1.2
  /// mm: on the 9 under 0.75 mm (where the plane rule runs) the wide fit cost automatic mode -0.0017 and
  /// the sweeps -0.0005 (both -0.0024); 0.55 lies between the 50k arch (0.49) and the finest labelled scan
  /// (docs/segmentation.md, "Outlines, round 16 (seg16a)").
  double plane_fine_below = 0.55;
  double plane_fine_radius = 1.2;  ///< mm
  int plane_sweeps = 8;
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

/// Every tooth vertex v (label a > 0) with a neighbour of another tooth b takes b when it lies nearer
/// b's plane than a's, from the side the surface is on: each crown's plane goes through the mean position
/// of its vertices within `plane_radius` of v (v left out) with their mean unit normal, and in the crease
/// between two crowns the surface is on each side the upper one of the two planes (the other runs beneath
/// it), so v goes to b when its height over b's plane is lower than over a's (heights taken along the
/// normals, signed so that the crease is a valley whatever the faces' orientation). Only where the two
/// mean normals' cosine is at most `plane_max_cosine`, and each side has 3 vertices or more. At a contact
/// narrower than an edge (a 0.3 mm blend at 0.29 mm edges) the normals of the vertices beside it mix both
/// faces (refine_contacts then errs), but the position is still on one plane. All vertices are decided on
/// the labels as given, then changed at once; seeds keep their label; gingiva (0) is never involved. With a
/// `region`, only its vertices are decided. Returns the vertices changed. Cost O(contact vertices x the
/// vertices within plane_radius). With `changed`, the changed vertices are also appended to it.
int settle_contacts_on_planes(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                              std::vector<int>& labels, const ContactOptions& options = {},
                              std::span<const int> region = {}, std::vector<int>* changed = nullptr);

}  // namespace orthoset
