// The arch curve: the line through the tooth centres seen from occlusal, for the classical arch forms.
//
// Plane coordinates (mm): x lateral, y anterior; the curve is symmetric about x = 0, passes through the
// origin (the midline between the central incisors) with tangent +x there and runs posteriorly (-y) on
// both sides. It is parametrised by signed arc length s from the midline: s > 0 on the +x side.
// Forms (clinical-conventions.md), each a one-parameter family solved so that the first molars' centres,
// at arc length `molar_arc_length`, lie `intermolar_width` apart:
//   parabola        y = -q x^2
//   ellipse         a quarter ellipse whose widest point lies 8 % beyond the first molars
//   beta            Braun's beta function y = D (3.0314 ((1/2 + x/W)(1/2 - x/W))^0.8 - 1), W = 1.15 x width
//   catenary        y = -(cosh(q x) - 1) / q
//   bonwill-hawley  anterior circle of radius `anterior_radius` through the canines, straight lines from
//                   the canines to the first molars
// Past the end of each form the curve continues straight along its end tangent.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace orthoset {

using Vec2 = Eigen::Vector2d;

enum class ArchForm { kBonwillHawley, kParabola, kEllipse, kBeta, kCatenary };

/// "bonwill-hawley", "parabola", "ellipse", "beta", "catenary"; throws InvalidInput for another name.
ArchForm parse_arch_form(std::string_view name);
std::string_view arch_form_name(ArchForm form);

struct ArchCurveOptions {
  ArchForm form = ArchForm::kBeta;
  double intermolar_width = 46;   ///< distance between the first molars' centres (mm)
  double molar_arc_length = 40;   ///< arc length from the midline to a first molar's centre (mm)
  double canine_arc_length = 17;  ///< Bonwill-Hawley: arc length to the canine's centre (mm)
  double anterior_radius = 22;    ///< Bonwill-Hawley: radius of the anterior circle (mm)
  double half_length = 70;        ///< the curve is built for |s| <= half_length (mm)
};

class ArchCurve {
 public:
  ArchCurve() = default;  ///< empty; only assign a built curve to it
  /// Solves the form's parameter and samples the curve every 0.1 mm. Throws InvalidInput when the width
  /// cannot be reached with the given arc length (e.g. width wider than twice the arc length).
  explicit ArchCurve(const ArchCurveOptions& options);

  double half_length() const noexcept { return half_length_; }
  /// Point at arc length s (clamped to [-half_length, half_length]).
  Vec2 point(double s) const;
  /// Unit tangent in the direction of increasing s, averaged over +-1 mm (smooth across kinks).
  Vec2 tangent(double s) const;
  /// Unit normal pointing to the buccal (outer) side: the tangent turned by +90 degrees.
  Vec2 buccal(double s) const;
  /// The solved form parameter (q, or the depth D for beta and ellipse, the molar depth for Bonwill-Hawley).
  double parameter() const noexcept { return parameter_; }
  /// The sampled half curve, s = 0, 0.1, ... (x >= 0 side).
  const std::vector<Vec2>& samples() const noexcept { return half_; }
  double sample_step() const noexcept { return step_; }

 private:
  std::vector<Vec2> half_;
  double step_ = 0.1;
  double half_length_ = 0;
  double parameter_ = 0;
};

}  // namespace orthoset
