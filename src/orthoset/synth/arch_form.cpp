#include "orthoset/synth/arch_form.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

constexpr std::array<std::pair<ArchForm, std::string_view>, 5> kNames = {{
    {ArchForm::kBonwillHawley, "bonwill-hawley"},
    {ArchForm::kParabola, "parabola"},
    {ArchForm::kEllipse, "ellipse"},
    {ArchForm::kBeta, "beta"},
    {ArchForm::kCatenary, "catenary"},
}};

// Dense polyline of the form's half curve (x >= 0) for parameter q; points from the origin outwards.
std::vector<Vec2> form_polyline(const ArchCurveOptions& o, double q) {
  constexpr int kSamples = 1500;
  const double half_w = 0.5 * o.intermolar_width;
  std::vector<Vec2> pts;
  pts.reserve(kSamples + 1);
  switch (o.form) {
    case ArchForm::kParabola:
    case ArchForm::kCatenary: {
      const double x_end = 2.0 * half_w;
      for (int i = 0; i <= kSamples; ++i) {
        const double x = x_end * i / kSamples;
        const double y = o.form == ArchForm::kParabola ? -q * x * x : -(std::cosh(q * x) - 1) / q;
        pts.emplace_back(x, y);
      }
      break;
    }
    case ArchForm::kEllipse: {
      const double a = 1.08 * half_w;
      for (int i = 0; i <= kSamples; ++i) {
        const double t = 0.5 * M_PI * i / kSamples;
        pts.emplace_back(a * std::sin(t), -q * (1 - std::cos(t)));
      }
      break;
    }
    case ArchForm::kBeta: {
      const double w = 2 * 1.15 * half_w;
      for (int i = 0; i <= kSamples; ++i) {
        // Denser near the end, where the curve turns vertical: x = (w/2) sin(t).
        const double x = 0.5 * w * std::sin(0.5 * M_PI * i / kSamples);
        const double u = std::max(0.0, (0.5 + x / w) * (0.5 - x / w));
        pts.emplace_back(x, q * (std::pow(u / 0.25, 0.8) - 1));  // = 3.0314 u^0.8 - 1, exactly 0 at x = 0
      }
      break;
    }
    case ArchForm::kBonwillHawley: {
      const double r = o.anterior_radius;
      const double theta_c = o.canine_arc_length / r;
      for (int i = 0; i <= kSamples / 2; ++i) {
        const double t = theta_c * i / (kSamples / 2);
        pts.emplace_back(r * std::sin(t), -r * (1 - std::cos(t)));
      }
      const Vec2 c = pts.back();
      const Vec2 m(half_w, q);
      for (int i = 1; i <= kSamples / 2; ++i)
        pts.push_back(c + (m - c) * (static_cast<double>(i) / (kSamples / 2)));
      break;
    }
  }
  return pts;
}

// Point at arc length s along a polyline, continued straight past its end.
Vec2 at_arc_length(const std::vector<Vec2>& pts, double s) {
  double acc = 0;
  for (size_t i = 1; i < pts.size(); ++i) {
    const double len = (pts[i] - pts[i - 1]).norm();
    if (acc + len >= s && len > 0) return pts[i - 1] + (pts[i] - pts[i - 1]) * ((s - acc) / len);
    acc += len;
  }
  const size_t n = pts.size();
  const Vec2 dir = (pts[n - 1] - pts[n - 2]).normalized();
  return pts[n - 1] + dir * (s - acc);
}

}  // namespace

ArchForm parse_arch_form(std::string_view name) {
  for (const auto& [form, n] : kNames) {
    if (n == name) return form;
  }
  throw InvalidInput(
      fmt::format("unknown arch form '{}': use bonwill-hawley, parabola, ellipse, beta or catenary", name));
}

std::string_view arch_form_name(ArchForm form) {
  for (const auto& [f, n] : kNames) {
    if (f == form) return n;
  }
  return "unknown";
}

ArchCurve::ArchCurve(const ArchCurveOptions& o) {
  const double half_w = 0.5 * o.intermolar_width;
  if (!(o.intermolar_width > 10 && o.molar_arc_length > half_w + 1)) {
    throw InvalidInput(fmt::format(
        "arch curve: an intermolar width of {:.1f} mm cannot be reached with {:.1f} mm of arch length to the "
        "first molar (the width must be > 10 mm and less than twice that length)",
        o.intermolar_width, o.molar_arc_length));
  }
  // x at the first molar's arc length decreases as the form deepens: bisect the form parameter.
  auto molar_x = [&](double q) { return at_arc_length(form_polyline(o, q), o.molar_arc_length).x(); };
  double lo, hi;
  switch (o.form) {
    case ArchForm::kParabola:
      lo = 1e-4, hi = 1.0;
      break;
    case ArchForm::kCatenary:
      lo = 1e-4, hi = 1.0;
      break;
    case ArchForm::kBonwillHawley: {
      if (o.canine_arc_length >= o.molar_arc_length || o.anterior_radius <= 1) {
        throw InvalidInput(
            "arch curve: Bonwill-Hawley needs the canine before the molar and a radius > 1 mm");
      }
      const double theta_c = o.canine_arc_length / o.anterior_radius;
      const Vec2 c(o.anterior_radius * std::sin(theta_c), -o.anterior_radius * (1 - std::cos(theta_c)));
      const double rest = o.molar_arc_length - o.canine_arc_length;
      const double dx = half_w - c.x();
      if (dx < 0 || rest < dx) {
        throw InvalidInput(
            fmt::format("arch curve: Bonwill-Hawley cannot reach an intermolar width of {:.1f} mm from a "
                        "canine at x = {:.1f} mm",
                        o.intermolar_width, c.x()));
      }
      lo = hi = c.y() - std::sqrt(rest * rest - dx * dx);
      break;
    }
    default:
      lo = 1.0, hi = 200.0;
      break;
  }
  if (o.form != ArchForm::kBonwillHawley) {
    if (molar_x(lo) < half_w || molar_x(hi) > half_w) {
      throw InvalidInput(
          fmt::format("arch curve: no {} arch has an intermolar width of {:.1f} mm at {:.1f} mm "
                      "of arch length",
                      arch_form_name(o.form), o.intermolar_width, o.molar_arc_length));
    }
    for (int it = 0; it < 60; ++it) {
      const double mid = o.form == ArchForm::kParabola || o.form == ArchForm::kCatenary ? std::sqrt(lo * hi)
                                                                                        : 0.5 * (lo + hi);
      (molar_x(mid) > half_w ? lo : hi) = mid;
    }
  }
  parameter_ = 0.5 * (lo + hi);
  const std::vector<Vec2> pts = form_polyline(o, parameter_);
  half_length_ = o.half_length;
  const int n = static_cast<int>(std::ceil(half_length_ / step_)) + 1;
  half_.reserve(static_cast<size_t>(n));
  // Resample at uniform arc length with one forward walk over the dense polyline.
  size_t seg = 1;
  double acc = 0;
  for (int i = 0; i < n; ++i) {
    const double s = i * step_;
    while (seg < pts.size() && acc + (pts[seg] - pts[seg - 1]).norm() < s) {
      acc += (pts[seg] - pts[seg - 1]).norm();
      ++seg;
    }
    if (seg < pts.size()) {
      const double len = (pts[seg] - pts[seg - 1]).norm();
      half_.push_back(pts[seg - 1] + (pts[seg] - pts[seg - 1]) * (len > 0 ? (s - acc) / len : 0.0));
    } else {
      const size_t m = pts.size();
      half_.push_back(pts[m - 1] + (pts[m - 1] - pts[m - 2]).normalized() * (s - acc));
    }
  }
}

Vec2 ArchCurve::point(double s) const {
  const double a = std::min(std::abs(s), half_length_) / step_;
  const size_t i = std::min(static_cast<size_t>(a), half_.size() - 2);
  const double t = a - static_cast<double>(i);
  Vec2 p = half_[i] * (1 - t) + half_[i + 1] * t;
  if (s < 0) p.x() = -p.x();
  return p;
}

Vec2 ArchCurve::tangent(double s) const {
  constexpr double kWindow = 1.0;
  const Vec2 d = point(s + kWindow) - point(s - kWindow);
  return d.normalized();
}

Vec2 ArchCurve::buccal(double s) const {
  const Vec2 t = tangent(s);
  return Vec2(-t.y(), t.x());
}

}  // namespace orthoset
