// Where each tooth of a synthetic arch stands: positions along the arch curve, ideal inclinations, and
// the malocclusion (crowding, spacing, rotations, tips, a missing tooth, an ectopic canine) on top.
//
// Arch frame (mm): x lateral, y anterior, z occlusal (crowns point +z), origin on the midline where the
// arch curve (through the tooth centres) crosses it, z = 0 the occlusal plane through the cusp tips.
// Upper arch: patient's left is +x (FDI quadrant 2 at x > 0, quadrant 1 at x < 0).
// Lower arch: patient's right is +x (quadrant 4 at x > 0, quadrant 3 at x < 0).
// (Both follow from right = anterior x superior, with superior = -z for the upper, +z for the lower jaw.)
//
// Tooth frame: `axes` columns are unit vectors in the arch frame: mesial (distal -> mesial, along the
// arch towards the midline), buccal (lingual -> buccal/labial) and occlusal (root -> crown, the long
// axis). Left and right teeth are mirror images, so their frames have opposite handedness.
// Angles (degrees), relative to the ideal pose: rotation about the long axis, + turns the mesial surface
// buccally; tip (angulation), + tips the crown mesially; torque (inclination), + tips the crown buccally.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "orthoset/io/labels.hpp"
#include "orthoset/synth/arch_form.hpp"
#include "orthoset/synth/tooth_shapes.hpp"

namespace orthoset {

/// A deviation of one tooth from its ideal pose.
struct ToothAdjustment {
  double rotation = 0;        ///< about the long axis (degrees), + mesial surface buccally
  double tip = 0;             ///< mesio-distal angulation (degrees), + crown mesially
  double torque = 0;          ///< bucco-lingual inclination (degrees), + crown buccally
  Vec3 shift = Vec3::Zero();  ///< (mesial, buccal, occlusal) translation (mm)
};

struct MalocclusionOptions {
  double crowding = 0;        ///< arch-length deficiency in the anterior segment, canine to canine (mm)
  double spacing = 0;         ///< extra space spread over the anterior contacts, midline included (mm)
  double irregularity = 0.3;  ///< 0..1: scale of seeded random deviations of every tooth
  std::vector<int> missing;   ///< FDI numbers of absent teeth (the space stays open)
  std::vector<int> ectopic;   ///< FDI numbers of canines erupted buccally and high
  std::map<int, ToothAdjustment> adjust;  ///< per FDI number, added to everything else
};

struct ArchLayoutOptions {
  Jaw jaw = Jaw::kUpper;
  ArchForm form = ArchForm::kBeta;
  double intermolar_width = 0;  ///< between the first molars' centres (mm); 0 = 47 upper, 42 lower, x scale
  double tooth_scale = 1.0;     ///< multiplies every tooth dimension
  int teeth_per_quadrant = 7;   ///< 6 (to the first molars) .. 8 (with third molars)
  double curve_of_spee = 1.5;   ///< depth of the curve of Spee at the premolars (mm)
  std::uint64_t seed = 1;
  MalocclusionOptions malocclusion;
};

struct ToothPlacement {
  int fdi = 0;
  int position = 0;  ///< 1..8
  double s = 0;      ///< arc length of the tooth centre along the arch curve (mm)
  double width = 0;  ///< mesio-distal width (mm)
  CrownShape shape;
  GumCollar collar;
  Vec3 origin = Vec3::Zero();                          ///< centre of the cervical line (mm), arch frame
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns mesial, buccal, occlusal
  ToothAdjustment applied;  ///< deviation from the ideal pose built into this layout
  /// Crown centre: on the long axis, half the crown height above the cervical line (mm).
  Vec3 centre() const { return origin + axes.col(2) * (0.5 * shape.height); }
};

struct ArchLayout {
  Jaw jaw = Jaw::kUpper;
  ArchCurve curve;
  std::vector<ToothPlacement> teeth;  ///< present teeth, ordered by s
  std::vector<int> missing;           ///< requested teeth left out
  double last_distal = 0;             ///< arc length of the distal surface of the last tooth (mm)
  /// Cervical-line heights interpolated between the teeth (missing ones included), for the gum band.
  std::vector<double> band_s, band_top, band_buccal, band_lingual;
};

/// FDI quadrant (1..4) of the arch side x > 0 (s > 0) or x < 0.
int quadrant_of_side(Jaw jaw, bool positive_x);

/// Throws InvalidInput for an invalid option (unknown FDI number in a list, a tooth of the other jaw,
/// teeth_per_quadrant outside 6..8, negative crowding, ...), naming the option.
ArchLayout make_arch_layout(const ArchLayoutOptions& options);

}  // namespace orthoset
