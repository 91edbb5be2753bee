// Quality of a gum deformation, measured against the rest arch: the properties issue 6 asks for.
#pragma once

#include <span>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct MorphQuality {
  int gum_faces = 0;
  int flipped_faces = 0;              ///< gum faces whose normal turned by more than 90°
  int flipped_bridge_faces = 0;       ///< of those, faces whose three corners all lie on tooth margins
                                      ///< (no free vertex: no gum morph can move them)
  int flipped_interdental_faces = 0;  ///< of those, faces within `interdental_distance` of the margins of two
                                      ///< different teeth (the interdental col between two crowns)
  int collapsed_faces = 0;            ///< gum faces whose area fell below 1 % of their rest area
  double max_dihedral_change_deg = 0;  ///< over every edge with a gum face (margin edges included), °
  double p99_dihedral_change_deg = 0;  ///< 99th percentile of the same, °
  double max_stretch = 1.0;            ///< largest moved / rest length over gum edges
  double min_stretch = 1.0;            ///< smallest moved / rest length over gum edges
  double max_gum_displacement = 0;     ///< mm, over gum vertices (margins excluded)
};

/// Compares `moved` (one position per arch vertex) with the rest arch over the gum faces of `parts`.
/// Dihedral angles are signed (convex > 0) angles between the normals of the two faces of an edge.
/// Throws InvalidInput on size mismatches. O(F log F).
/// `interdental_distance` (mm) delimits the interdental region for flipped_interdental_faces.
MorphQuality morph_quality(const Mesh& arch, const ArchParts& parts, std::span<const Vec3> moved,
                           double interdental_distance = 1.5);

}  // namespace orthoset
