#include "orthoset/synth/arch_field.hpp"

#include <algorithm>
#include <cmath>

#include "orthoset/synth/smooth_ops.hpp"

namespace orthoset {
namespace {

constexpr double kBandStep = 0.25;    // mm, spacing of the layout's band tables
constexpr double kBandSlope = 0.325;  // tan(18 deg): the alveolar ridge widens apically
constexpr double kBandSlopeCos = 0.951;
constexpr double kCrestRounding = 2.5;  // mm
constexpr double kRetromolar = 3.0;     // gum band continues this far past the last tooth (mm)
constexpr double kCollarBlend = 1.0;    // mm
constexpr double kGridRadius = 30.0;    // mm around the arch curve

double lattice(std::uint64_t seed, std::int64_t i, std::int64_t j, std::int64_t k) {
  std::uint64_t z = seed ^ (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull) ^
                    (static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full) ^
                    (static_cast<std::uint64_t>(k) * 0x165667B19E3779F9ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;  // [-1, 1)
}

// Trilinear value noise in [-1, 1] with smoothstep fades, feature size 1 (scale the point).
double value_noise(std::uint64_t seed, const Vec3& p) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy),
             k = static_cast<std::int64_t>(fz);
  auto fade = [](double t) { return t * t * (3 - 2 * t); };
  const double u = fade(p.x() - fx), v = fade(p.y() - fy), w = fade(p.z() - fz);
  double acc = 0;
  for (int c = 0; c < 8; ++c) {
    const int a = c & 1, b = (c >> 1) & 1, e = (c >> 2) & 1;
    const double wt = (a ? u : 1 - u) * (b ? v : 1 - v) * (e ? w : 1 - w);
    acc += wt * lattice(seed, i + a, j + b, k + e);
  }
  return acc;
}

}  // namespace

ArchField::ArchField(const ArchLayout& layout, const ArchFieldOptions& options)
    : layout_(layout), options_(options), grid_(layout.curve, kGridRadius, 0.2) {
  for (const ToothPlacement& t : layout.teeth) {
    to_local_.push_back(t.axes.transpose());
    const double r = bounding_radius(t.shape) + t.collar.thickness + t.collar.papilla + 2.0;
    sphere_centre_.push_back(t.origin + t.axes.col(2) * (0.5 * t.shape.height));
    sphere_radius_.push_back(r);
  }
  const double lowest = *std::min_element(layout.band_top.begin(), layout.band_top.end());
  base_z_ = lowest - options.base_depth;
  double mean_top = 0;
  for (double t : layout.band_top) mean_top += t;
  mean_top /= static_cast<double>(layout.band_top.size());
  palate_top_ = mean_top - 0.5;
  palate_depth_ = std::max(0.0, std::min(options.palate_depth, palate_top_ - base_z_ - 2.0));
  palate_back_y_ = layout.curve.point(layout.last_distal + kRetromolar).y();
  noise_seed_ = options.seed * 0x9E3779B97F4A7C15ull + 7;
}

double ArchField::band(const Vec3& p) const {
  const ArchCoordinates ac = grid_.at(p.x(), p.y());
  const std::vector<double>& bs = layout_.band_s;
  const double f = std::clamp((ac.s - bs.front()) / kBandStep, 0.0, static_cast<double>(bs.size() - 2));
  const size_t i = static_cast<size_t>(f);
  const double t = f - static_cast<double>(i);
  auto lerp = [&](const std::vector<double>& v) { return v[i] * (1 - t) + v[i + 1] * t; };
  const double top = lerp(layout_.band_top), wb = lerp(layout_.band_buccal), wl = lerp(layout_.band_lingual);
  // The alveolar ridge widens over its first few millimetres, then the walls drop straight to the base.
  constexpr double kSlopeDepth = 5.0;
  const double h = kSlopeDepth * std::tanh((top - p.z()) / kSlopeDepth);
  const double buc = (ac.d - wb - h * kBandSlope) * kBandSlopeCos;
  const double lin = (-ac.d - wl - h * kBandSlope) * kBandSlopeCos;
  double g = smooth_max(std::max(buc, lin), p.z() - top, kCrestRounding);
  g = smooth_max(g, std::abs(ac.s) - (layout_.last_distal + kRetromolar), 3.0);
  if (layout_.jaw == Jaw::kUpper && palate_depth_ > 0) {
    constexpr double kW0 = 3.0, kLambda = 5.0;
    const double q = std::max(0.0, -ac.d - kW0);
    const double e = std::exp(-q / kLambda);
    const double height = palate_top_ - palate_depth_ * (1 - e);
    const double slope = palate_depth_ / kLambda * e;
    double vault = (p.z() - height) / std::sqrt(1 + slope * slope);
    vault = smooth_max(vault, ac.d + kW0 - 1.0, 2.0);
    vault = smooth_max(vault, palate_back_y_ - p.y(), 3.0);
    g = smooth_min(g, vault, 2.0);
  }
  return g;
}

double ArchField::noise(const Vec3& p) const {
  if (options_.noise <= 0) return 0;
  return options_.noise *
         (0.65 * value_noise(noise_seed_, p / 1.5) + 0.35 * value_noise(noise_seed_ + 1, p / 0.5));
}

ArchField::Eval ArchField::evaluate(const Vec3& p) const {
  Eval e{band(p), 1e9, -1, 1e9};
  const size_t n = layout_.teeth.size();
  for (size_t i = 0; i < n; ++i) {
    const double reach = (p - sphere_centre_[i]).norm() - sphere_radius_[i];
    if (reach > std::min(e.gum, e.teeth) + 2.0) continue;
    const ToothPlacement& t = layout_.teeth[i];
    const CrownFields f = crown_fields(t.shape, to_local_[i] * (p - t.origin), t.collar);
    e.teeth = smooth_min(e.teeth, f.crown, options_.tooth_blend);
    e.gum = smooth_min(e.gum, f.collar, kCollarBlend);
    if (f.crown < e.best_tooth) {
      e.best_tooth = f.crown;
      e.tooth = static_cast<int>(i);
    }
  }
  return e;
}

double ArchField::operator()(const Vec3& p) const {
  const Eval e = evaluate(p);
  const double arch = smooth_min(e.gum, e.teeth, options_.gum_blend);
  return std::max(arch, base_z_ - p.z()) + noise(p);
}

ArchField::Parts ArchField::parts(const Vec3& p) const {
  const Eval e = evaluate(p);
  return {e.tooth, e.best_tooth, e.gum};
}

double ArchField::crown(const Vec3& p, int tooth) const {
  const ToothPlacement& t = layout_.teeth[static_cast<size_t>(tooth)];
  return crown_distance(t.shape, to_local_[static_cast<size_t>(tooth)] * (p - t.origin));
}

BoundingBox ArchField::bounds() const {
  BoundingBox b;
  for (size_t i = 0; i < sphere_centre_.size(); ++i) {
    b.extend(sphere_centre_[i] - Vec3::Constant(sphere_radius_[i]));
    b.extend(sphere_centre_[i] + Vec3::Constant(sphere_radius_[i]));
  }
  const double reach = layout_.last_distal + kRetromolar + 3.0;
  const double wide = 8.0 + kBandSlope * 6.0;
  for (double s = -reach; s <= reach; s += 1.0) {
    const Vec2 c = layout_.curve.point(s);
    b.extend(Vec3(c.x() - wide, c.y() - wide, base_z_ - 1.0));
    b.extend(Vec3(c.x() + wide, c.y() + wide, base_z_ - 1.0));
  }
  b.min.z() = base_z_ - 1.0;
  return b;
}

}  // namespace orthoset
