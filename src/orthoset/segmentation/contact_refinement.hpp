// Where two crowns touch: each vertex of the contact goes to the crown whose surface it continues.
//
// Between two crowns the groove is a crease narrower than an edge (the contact), and the concavity of the
// two vertex rows beside it, which the outline cut goes by, is about equal: which row a crown gets is
// close to chance. The two crowns' surfaces, though, meet at an angle there, so a contact vertex's normal is
// nearer the normals of its own crown's side than of the other's.
//
// Where the gingiva rises between two crowns (the papilla), its groove against each crown bends sharply and
// the outline cut tends to run one row on the gum's side of the deepest line; a crown vertex there whose
// normal faces the gingiva's way rather than its crown's is gingiva (release_gum_on_normals).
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
  /// settle_contacts_on_planes with a median edge (settle_contacts_until_stable passes the mesh's): where
  /// plane_wide_rings median edges reach past plane_radius (a mesh coarser than 0.45 mm; 0 = never), each
  /// side's plane is first fitted over that wider ball, and decides only where both sides lie flat on their
  /// planes (RMS distance at most plane_wide_flatness median edges; < 0 = never); elsewhere the fit over
  /// plane_radius decides as before. At 20k vertices (0.6-0.7 mm edges) plane_radius holds about one ring,
  /// so that hardly a vertex has 3 on each side off the contested rows (the rule decided 5 of the 345
  /// contact vertices of 20k seed 2). A wide fit alone costs the labelled scans under 0.75 mm, whose
  /// decimated contacts are not planes (their labels disagree with the planes' split at 20-25 % of the
  /// vertices, the synthetic arches' at 3 %); their crowns' sides are rarely that flat (seg18c,
  /// docs/segmentation.md, "Coarse arches, round 18 (seg18c)").
  double plane_wide_rings = 2.0;     ///< median edges
  double plane_wide_flatness = 0.2;  ///< median edges
  /// release_gum_on_normals (the papillae): a crown vertex on the outline goes to the gingiva where its
  /// normal is nearer the gingiva's mean normal than its crown's, within gum_contact_distance of another
  /// crown. Both means are taken over the vertices within max(gum_radius, gum_rings median edges): 1.0 mm
  /// (3.4 rings) at 100k vertices, 1.4 mm (2.25 rings) at 20k; wider fits reach round the crown's own
  /// curvature (20k: 2.0 mm cost 0.9640 -> 0.9583; 100k upper seed 7: 1.3 mm 0.9768). seg17d, automatic,
  /// default options: 100k upper seed 7 0.9784 -> 0.9811, 50k seed 18 0.9781 -> 0.9795, 20k seeds 1 / 2
  /// 0.9640 / 0.9574 -> 0.9672 / 0.9616; on the 9 labelled scans where it runs (median edge under 0.75 mm)
  /// automatic / seeded -0.0004 / -0.0003 on their mean, no id changes (whole corpus -0.00003 / -0.00002;
  /// everywhere on the outline instead of at the papillae: synthetic up to twice the gain, the 9 real
  /// scans -0.0035 / -0.0040)
  /// (docs/segmentation.md, "Papillae and contacts, round 17 (seg17d)").
  double gum_radius = 1.0;            ///< mm (0 = off)
  double gum_rings = 2.25;            ///< median edges
  double gum_margin = 0.0;            ///< cosine by which the gingiva's side must be nearer (-2..2)
  double gum_contact_distance = 2.5;  ///< mm (0 = off)
  /// settle_contacts_until_stable repeats release_gum_on_normals at most this often: the synthetic arches
  /// settle in 2-3 sweeps (100k upper seed 7: 96 / 10 / 1 changes), while on the 213k-face unlabelled scan
  /// every sweep after the first still takes about 30 vertices (eight sweeps: 429 then 31-37 each), a walk
  /// into the crown that no label can check there.
  int gum_sweeps = 3;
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
/// vertices within plane_radius). With `changed`, the changed vertices are also appended to it. With a
/// `median_edge` (mm; 0 = none) whose plane_wide_rings reach past plane_radius, the planes are first fitted
/// over that wider ball and decide where both sides lie within plane_wide_flatness median edges (RMS) of
/// their planes, the fit over plane_radius elsewhere.
int settle_contacts_on_planes(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                              std::vector<int>& labels, const ContactOptions& options = {},
                              std::span<const int> region = {}, std::vector<int>* changed = nullptr,
                              double median_edge = 0);

/// Every crown vertex v (label a > 0) next to the gingiva (0), with a vertex of another crown within
/// `gum_contact_distance` of it (at a papilla), goes to the gingiva when its unit normal is nearer, by more
/// than `gum_margin` in cosine, the mean unit normal of the gingiva's vertices within r = max(gum_radius,
/// gum_rings x `median_edge`) of v than the mean unit normal of a's vertices there (neighbourhoods reached
/// through vertices within the distance; each side off the contested row: no neighbour of the other side;
/// 3 vertices or more each). All vertices are decided on the labels as given, then changed at once; seeds
/// keep their label. With a `region`, only its vertices are decided; with `changed`, the changed vertices
/// are appended to it. Returns the vertices changed. Cost O(margin vertices x the vertices within r).
int release_gum_on_normals(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                           std::vector<int>& labels, const ContactOptions& options, double median_edge,
                           std::span<const int> region = {}, std::vector<int>* changed = nullptr);

}  // namespace orthoset
