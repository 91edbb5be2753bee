// Implicit crown shapes of the permanent teeth, one per tooth type, sized from standard tooth-width tables.
//
// Each crown is a distance-like field in the tooth-local frame (mm):
//   x: mesial (+) / distal (-), along the arch;   y: buccal/labial (+) / lingual (-);
//   z: occlusal (+), along the long axis; z = 0 at the cervical line (cemento-enamel junction), where the
//   crown meets its root. The crown spans 0 <= z <= crown_height; a short root continues below z = 0 so
//   that the crown can be sunk into the gum.
// The field is negative inside, positive outside and approximately the Euclidean distance to the surface
// within a few millimetres of it (gradient magnitude within about [0.7, 1.3]); far away it stays a
// conservative estimate bounded by bounding_radius().
//
// Shape: a superellipse cross-section whose mesio-distal and bucco-lingual half-widths vary with height
// (cervical constriction, height of contour, thin incisal edge of incisors), capped by an occlusal
// height field with the type's cusps (incisal edge, canine cusp, two premolar cusps, four or five molar
// cusps around a central fossa), the edge between the two rounded by a smooth maximum.
#pragma once

#include <array>
#include <string_view>

#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// Crown sizes (mm) from standard tables (Wheeler's dental anatomy, mean permanent dentition).
struct ToothDimensions {
  double mesiodistal = 0;            ///< crown width at the contacts (mm)
  double mesiodistal_cervical = 0;   ///< width at the cervical line (mm)
  double buccolingual = 0;           ///< crown depth at the height of contour (mm)
  double buccolingual_cervical = 0;  ///< depth at the cervical line (mm)
  double crown_height = 0;           ///< cervical line to cusp tip or incisal edge (mm)
};

/// FDI position 1 (central incisor) .. 8 (third molar) of the upper or lower jaw. Throws InvalidInput for
/// another position or an unknown jaw.
ToothDimensions standard_tooth_dimensions(Jaw jaw, int position);

/// Human-readable type name of a position ("central incisor", "first molar", ...).
std::string_view tooth_type_name(int position);

/// A Gaussian bump of the occlusal height field (mm, in the local frame).
struct Cusp {
  double x = 0, y = 0;  ///< centre (mm)
  double height = 0;    ///< above the fossa floor (mm)
  double radius = 1;    ///< Gaussian sigma (mm)
};

/// Everything the crown field needs; build with make_crown_shape().
struct CrownShape {
  int position = 1;  ///< FDI position 1..8
  Jaw jaw = Jaw::kUpper;
  double height = 0;       ///< crown height (mm)
  double root_length = 4;  ///< root continued below z = 0 (mm)
  double exponent = 2.2;   ///< superellipse exponent of the cross-section
  // Half-widths (mm) at the control heights z = 0, z_mid, height (fractions of height below).
  double a_cervical = 0, a_max = 0, a_top = 0, a_max_at = 0.6;  ///< mesio-distal half-width
  double b_cervical = 0, b_max = 0, b_top = 0, b_max_at = 0.3;  ///< buccal half-depth
  double l_cervical = 0, l_max = 0, l_top = 0, l_max_at = 0.3;  ///< lingual half-depth
  double fossa = 0;            ///< occlusal table floor below the crown height (mm)
  double table_offset = 0;     ///< lowers the table so that the highest cusp tip is at `height` (mm)
  double edge_rounding = 0.8;  ///< smooth-max radius between the sides and the occlusal table (mm)
  // Occlusal height field T(x, y) = height - fossa + sum of cusps - corner drop - tip slopes.
  std::array<Cusp, 5> cusps{};
  int num_cusps = 0;
  double tip_x = 0;      ///< canine: mesio-distal position of the cusp tip (mm)
  double tip_slope = 0;  ///< canine: slope of the cusp ridges (mm per mm)
  double corner_drop_mesial = 0, corner_drop_distal = 0;  ///< incisors: rounding of the incisal corners (mm)
};

/// The crown of FDI position `position` in `jaw`, scaled uniformly by `scale` (1 = table size).
CrownShape make_crown_shape(Jaw jaw, int position, double scale = 1.0);

/// Signed distance-like field of the crown (see the file comment); `p` in the tooth-local frame (mm).
double crown_distance(const CrownShape& shape, const Vec3& p);

/// The gum cuff around a tooth's neck: the root and cervical crown outline inflated by `thickness`, up to
/// a scalloped gingival margin at z = margin + papilla * min(1, (x / a_cervical)^2) (low at the middle of
/// the tooth, high towards the contacts, where neighbouring cuffs meet as the interdental papilla), down
/// to z = -depth. All in the tooth-local frame (mm).
struct GumCollar {
  double margin = 0.8;     ///< gingival margin above the cervical line at the middle of the tooth (mm)
  double papilla = 3.0;    ///< rise of the margin towards the contacts (mm)
  double thickness = 1.0;  ///< gum thickness over the tooth (mm)
  double depth = 7.0;      ///< the cuff ends this far below the cervical line (mm)
};

struct CrownFields {
  double crown = 0;   ///< crown_distance()
  double collar = 0;  ///< distance-like field of the gum collar
};

/// Both fields at once (they share the cross-section evaluation).
CrownFields crown_fields(const CrownShape& shape, const Vec3& p, const GumCollar& collar);

/// Radius (mm) of a sphere around the local point (0, 0, height / 2) holding the whole crown and root.
double bounding_radius(const CrownShape& shape);

}  // namespace orthoset
