// Tooth-local frames (../shared/reference/clinical-conventions.md, "Tooth-local frame"), computed from
// a cut arch (tooth_extraction.hpp). Definitions and signs, all unit vectors in scan coordinates:
//   origin    the area centroid of the crown surface (mm); the default pivot of a tooth pose.
//   occlusal  the long axis: normal of the least-squares plane of the gingival margin, pointing from
//             the margin toward the crown (positive = extrusion, negative = intrusion). If it leans more
//             than 45° from the arch's occlusal direction (the area-weighted mean of all teeth's), the
//             arch direction is used instead.
//   mesial    along the arch toward the midline (positive = mesial, negative = distal): the direction
//             from the distal neighbour's origin to the mesial neighbour's origin (the central incisors'
//             mesial neighbour is the other central incisor; a missing neighbour is replaced by the
//             tooth itself), made orthogonal to `occlusal`.
//   buccal    occlusal x mesial or its opposite, whichever points away from the arch centre (the mean of
//             all tooth origins): positive = buccal/labial, negative = lingual/palatal.
// The frame (mesial, buccal, occlusal) is right-handed in quadrants 2 and 4 (and 6, 8) and left-handed in
// quadrants 1 and 3 (5, 7): `handedness` says which (+1/-1). Rotations, in degrees, right-hand rule:
//   rotation = about +occlusal, tip (angulation) = about +buccal, torque (inclination) = about +mesial.
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct ToothFrame {
  int fdi = 0;
  Vec3 origin = Vec3::Zero();     ///< mm
  Vec3 occlusal = Vec3::UnitZ();  ///< unit: margin -> crown tip (extrusion +)
  Vec3 mesial = Vec3::UnitX();    ///< unit: toward the midline along the arch (mesial +)
  Vec3 buccal = Vec3::UnitY();    ///< unit: away from the arch centre (buccal/labial +)
  int handedness = 1;             ///< +1 when (mesial, buccal, occlusal) is right-handed, else -1
  /// Columns mesial, buccal, occlusal: local -> scan coordinates.
  Eigen::Matrix3d axes() const;
};

struct ArchFrames {
  Vec3 occlusal = Vec3::UnitZ();  ///< unit: the arch's occlusal direction (gum -> crowns)
  Vec3 centre = Vec3::Zero();     ///< mm: mean of the tooth origins
  std::vector<ToothFrame> teeth;  ///< same order as ArchParts::teeth
};

/// Frames of every tooth of `parts` (cut from `arch`). Throws InvalidInput when parts do not match.
ArchFrames tooth_frames(const Mesh& arch, const ArchParts& parts);

/// Position of an FDI tooth along the arch: negative on the patient's right (quadrants 1, 4, 5, 8),
/// positive on the left, |value| = position from the midline (1 = central incisor).
int arch_position(int fdi) noexcept;

}  // namespace orthoset
