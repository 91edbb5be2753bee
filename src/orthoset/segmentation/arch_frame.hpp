// The frame of a scanned arch, found from the geometry alone (scans come in any orientation).
//
// occlusal: the direction from the gingiva to the biting surfaces. The axis is the direction of least
//   spread of the surface (an arch is wide and deep but flat); its sign is that of the surface's vector
//   area (sum of area-weighted face normals), which for an open scan of crowns standing on gingiva points
//   towards the crowns. A closed scan (no border, vector area ~0) falls back to the side where the more
//   convex (cusp) vertices lie.
// arch: a parabola fitted in the occlusal plane through the highest part of the surface (the crowns);
//   `anterior` points from the molars to the apex (the incisors), `lateral` completes the frame
//   (lateral = anterior x occlusal, so it is a fixed side of the image, not yet the patient's right).
#pragma once

#include <array>
#include <span>
#include <utility>
#include <vector>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

struct ArchFrame {
  Vec3 origin = Vec3::Zero();     ///< mm: apex of the fitted arch parabola, in the occlusal plane
  Vec3 occlusal = Vec3::UnitZ();  ///< unit
  Vec3 anterior = Vec3::UnitY();  ///< unit, perpendicular to occlusal
  Vec3 lateral = Vec3::UnitX();   ///< unit, anterior x occlusal
  double curvature = 0.0;         ///< 1/mm: the parabola y = -curvature * x² (arch frame coordinates)
  /// Position in the arch frame: x lateral, y anterior, z occlusal height (mm).
  Vec3 local(const Vec3& p) const {
    return {(p - origin).dot(lateral), (p - origin).dot(anterior), (p - origin).dot(occlusal)};
  }
  /// Signed arc length (mm) along the parabola to the foot of the perpendicular from the point's projection
  /// onto the occlusal plane; negative on the -lateral side.
  double arch_position(const Vec3& p) const;
};

/// The arch as a curve through the crowns: y = sum a_j x^j (j = 0..4) in the frame's (lateral, anterior)
/// coordinates, fitted to crown centroids; positions along it are arc lengths from the curve's apex (its
/// most anterior point), negative on the -lateral side.
struct CrownCurve {
  ArchFrame frame;
  std::array<double, 5> a{};       ///< polynomial coefficients (mm^(1-j))
  double x_apex = 0;               ///< mm: lateral coordinate of the apex
  double x_min = -60, x_max = 60;  ///< mm: range of the arc-length table
  std::vector<double> arc;         ///< arc length at x_min + i * step (mm), zero at the apex
  double step = 0.25;              ///< mm
  double y(double x) const;
  double dy(double x) const;
  /// Arc length (mm) to the foot of the perpendicular from p's projection, and the signed offset (mm,
  /// + = anterior/outside of the curve).
  std::pair<double, double> locate(const Vec3& p) const;
};

/// Fits the arch curve to points (weights >= 0) in the frame's plane by weighted least squares, twice
/// more without the points farther than `outlier` mm from the curve. A parabola through the frame's
/// arch when fewer than 6 points carry weight.
CrownCurve fit_crown_curve(const ArchFrame& frame, const std::vector<Vec3>& points,
                           const std::vector<double>& weights, double outlier = 8.0);

/// Arch position (mm along `curve`) of the arch's mirror axis: the in-plane line about which the points
/// (weights >= 0, those within `outlier` mm of the curve) lie most symmetrically, found as the axis of the
/// best-fitting even quartic v = b0 + b2 u² + b4 u⁴ over axis directions within ±`max_angle` degrees of
/// the frame's anterior and axis positions within ±`max_shift` mm of the curve's apex. A tooth missing
/// on one side moves it little (the fit is to the curve's shape, not to the teeth's count), unlike the
/// apex of a flat anterior segment, which a slight tilt of the frame moves by a tooth width. Returns 0
/// (the apex) with fewer than 6 points.
double mirror_axis_position(const CrownCurve& curve, const std::vector<Vec3>& points,
                            const std::vector<double>& weights, double outlier = 8.0, double max_angle = 20.0,
                            double max_shift = 12.0);

/// Throws InvalidInput for a mesh with fewer than 10 vertices.
ArchFrame find_arch_frame(const Mesh& mesh, const MeshTopology& topo, const Curvature& curvature);

}  // namespace orthoset
