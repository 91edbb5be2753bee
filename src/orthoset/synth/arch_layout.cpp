#include "orthoset/synth/arch_layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "orthoset/mesh/error.hpp"
#include "orthoset/synth/seeded_random.hpp"

namespace orthoset {
namespace {

// Ideal long-axis inclinations (degrees) by position 1..8: torque (+ crown buccal), tip (+ crown mesial).
constexpr double kUpperTorque[8] = {16, 12, 6, 0, -1, -4, -5, -5};
constexpr double kLowerTorque[8] = {14, 12, 4, -4, -8, -12, -14, -14};
constexpr double kUpperTip[8] = {5, 8, 10, 3, 3, 4, 3, 2};
constexpr double kLowerTip[8] = {2, 2, 5, 3, 3, 3, 2, 1};
// Rise of the gingival margin towards the contacts (mm) by position.
constexpr double kUpperPapilla[8] = {3.6, 3.3, 3.2, 2.6, 2.4, 2.0, 1.8, 1.5};
constexpr double kLowerPapilla[8] = {3.0, 3.0, 3.1, 2.6, 2.4, 2.0, 1.8, 1.5};

constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rot_y(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d rot_z(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

double sign_of(SeededRandom& rng, double p_positive) {
  return rng.uniform() < p_positive ? 1.0 : -1.0;
}

}  // namespace

int quadrant_of_side(Jaw jaw, bool positive_x) {
  if (jaw == Jaw::kUpper) return positive_x ? 2 : 1;
  return positive_x ? 4 : 3;
}

ArchLayout make_arch_layout(const ArchLayoutOptions& o) {
  if (o.jaw != Jaw::kUpper && o.jaw != Jaw::kLower)
    throw InvalidInput("synth: the jaw must be upper or lower");
  if (o.teeth_per_quadrant < 6 || o.teeth_per_quadrant > 8) {
    throw InvalidInput(fmt::format("synth: {} teeth per quadrant; use 6, 7 or 8 (12, 14 or 16 teeth)",
                                   o.teeth_per_quadrant));
  }
  const MalocclusionOptions& mo = o.malocclusion;
  if (mo.crowding < 0 || mo.crowding > 12) throw InvalidInput("synth: crowding must be within 0..12 mm");
  if (mo.spacing < 0 || mo.spacing > 12) throw InvalidInput("synth: spacing must be within 0..12 mm");
  if (mo.irregularity < 0 || mo.irregularity > 1)
    throw InvalidInput("synth: irregularity must be within 0..1");
  const bool upper = o.jaw == Jaw::kUpper;
  const int qpos = quadrant_of_side(o.jaw, true), qneg = quadrant_of_side(o.jaw, false);
  auto check_fdi = [&](int fdi, const char* what) {
    const int q = fdi / 10, p = fdi % 10;
    if ((q != qpos && q != qneg) || p < 1 || p > o.teeth_per_quadrant) {
      throw InvalidInput(
          fmt::format("synth: {} names tooth {}, which is not one of the {} {} teeth generated", what, fdi,
                      2 * o.teeth_per_quadrant, upper ? "upper" : "lower"));
    }
  };
  for (int f : mo.missing) check_fdi(f, "--missing");
  for (int f : mo.ectopic) {
    check_fdi(f, "--ectopic");
    if (f % 10 != 3)
      throw InvalidInput(fmt::format("synth: --ectopic names tooth {}, which is not a canine", f));
  }
  for (const auto& [f, adj] : mo.adjust) check_fdi(f, "a per-tooth adjustment");

  SeededRandom rng(o.seed * 0x2545F4914F6CDD1Dull + (upper ? 17 : 29));
  const int n = o.teeth_per_quadrant;
  // Tooth widths: table x scale x a per-position variation shared by both sides.
  std::vector<double> size_factor(9, 1.0);
  for (int p = 1; p <= 8; ++p)
    size_factor[static_cast<size_t>(p)] = 1.0 + std::clamp(0.025 * rng.normal(), -0.06, 0.06);

  struct Side {
    int quadrant;
    double sign;  // +1: x > 0
    std::vector<double> width, gap,
        s;  // index by position 1..n (gap[p] = gap distal of p; gap[0] = half midline)
  };
  std::array<Side, 2> sides{Side{qpos, 1.0, {}, {}, {}}, Side{qneg, -1.0, {}, {}, {}}};
  constexpr double kContactGap = 0.05;  // mm: neighbours touch
  for (Side& side : sides) {
    side.width.assign(static_cast<size_t>(n) + 1, 0);
    side.gap.assign(static_cast<size_t>(n) + 1, kContactGap);
    side.s.assign(static_cast<size_t>(n) + 1, 0);
    for (int p = 1; p <= n; ++p) {
      side.width[static_cast<size_t>(p)] = standard_tooth_dimensions(o.jaw, p).mesiodistal * o.tooth_scale *
                                           size_factor[static_cast<size_t>(p)];
    }
    side.gap[0] = 0.5 * kContactGap;
    // Anterior contacts: half midline + 1-2, 2-3, 3-4 on each side: 3.5 contacts per side.
    for (int c = 0; c <= 3; ++c) {
      const double share = c == 0 ? 0.5 : 1.0;
      side.gap[static_cast<size_t>(c)] += share * (mo.spacing / 7.0 - mo.crowding / 7.0);
    }
    const int canine = side.quadrant * 10 + 3;
    if (contains(mo.ectopic, canine)) {  // the neighbours drift into the canine's space
      side.gap[2] -= 0.2 * side.width[3];
      side.gap[3] -= 0.2 * side.width[3];
    }
    double s = side.gap[0];
    for (int p = 1; p <= n; ++p) {
      s += 0.5 * side.width[static_cast<size_t>(p)];
      side.s[static_cast<size_t>(p)] = s;
      s += 0.5 * side.width[static_cast<size_t>(p)] + side.gap[static_cast<size_t>(p)];
    }
  }

  ArchLayout layout;
  layout.jaw = o.jaw;
  ArchCurveOptions co;
  co.form = o.form;
  co.intermolar_width = o.intermolar_width > 0 ? o.intermolar_width : (upper ? 47.0 : 42.0) * o.tooth_scale;
  co.molar_arc_length = 0.5 * (sides[0].s[6] + sides[1].s[6]);
  co.canine_arc_length = 0.5 * (sides[0].s[3] + sides[1].s[3]);
  co.anterior_radius = 0.5 * (sides[0].s[3] + sides[1].s[3]) + 0.25 * (sides[0].width[3] + sides[1].width[3]);
  layout.last_distal =
      std::max(sides[0].s[static_cast<size_t>(n)] + 0.5 * sides[0].width[static_cast<size_t>(n)],
               sides[1].s[static_cast<size_t>(n)] + 0.5 * sides[1].width[static_cast<size_t>(n)]);
  co.half_length = layout.last_distal + 20;
  layout.curve = ArchCurve(co);
  const ArchCurve& curve = layout.curve;

  const double spee_start = 0.5 * (sides[0].s[3] + sides[1].s[3]);
  const double spee_end = 0.5 * (sides[0].s[static_cast<size_t>(n)] + sides[1].s[static_cast<size_t>(n)]);
  // Curve of Spee (lower: premolars below the line from incisors to molars; upper: the compensating
  // curve), and incisal edges standing proud of the posterior occlusal plane (for the overbite).
  const double anterior_rise = (upper ? 1.3 : 0.9) * o.tooth_scale;
  const double rise_end = 0.5 * (sides[0].s[4] + sides[1].s[4]);
  auto spee = [&](double s) {
    const double t = std::clamp((std::abs(s) - spee_start) / (spee_end - spee_start), 0.0, 1.0);
    const double r = std::clamp(std::abs(s) / rise_end, 0.0, 1.0);
    return (upper ? 1.0 : -1.0) * o.curve_of_spee * std::sin(M_PI * t) +
           anterior_rise * (1 - r * r * (3 - 2 * r));
  };

  struct BandKnot {
    double s, top, buccal, lingual;
  };
  std::vector<BandKnot> knots;
  for (const Side& side : sides) {
    for (int p = 1; p <= n; ++p) {
      const size_t pi = static_cast<size_t>(p);
      const int fdi = side.quadrant * 10 + p;
      const double s = side.sign * side.s[pi];
      ToothPlacement t;
      t.fdi = fdi;
      t.position = p;
      t.s = s;
      t.width = side.width[pi];
      t.shape = make_crown_shape(o.jaw, p, o.tooth_scale * size_factor[pi]);
      t.collar.margin = 0.8 * o.tooth_scale;
      t.collar.papilla = (upper ? kUpperPapilla : kLowerPapilla)[p - 1] * o.tooth_scale *
                         std::clamp(1.0 + 0.08 * rng.normal(), 0.8, 1.2);
      t.collar.thickness = 1.0 * o.tooth_scale;
      t.collar.depth = 7.0 * o.tooth_scale;

      // Deviations from the ideal pose (always drawn, so a missing tooth does not reshuffle the others).
      ToothAdjustment adj;
      const double irr = mo.irregularity;
      adj.rotation = irr * 8.0 * rng.normal();
      adj.tip = irr * 2.5 * rng.normal();
      adj.torque = irr * 2.5 * rng.normal();
      adj.shift = Vec3(0, irr * 0.4 * rng.normal(), irr * 0.3 * rng.normal());
      const double rot_sign = sign_of(rng, 0.5);
      const double bl_sign = sign_of(rng, p == 2 ? 0.25 : (p == 3 ? 0.75 : 0.5));
      if (p <= 3) {  // crowding: overlapping anterior teeth rotate and step out of line
        const double before = p == 1 ? 2 * side.gap[0] : side.gap[pi - 1];
        const double overlap = 0.5 * (std::max(0.0, -before) + std::max(0.0, -side.gap[pi]));
        adj.rotation += rot_sign * std::min(35.0, 110.0 * overlap / t.width);
        adj.shift.y() += bl_sign * std::min(2.5, 1.3 * overlap);
      }
      if (contains(mo.ectopic, fdi)) {  // high, buccally erupted canine
        adj.shift.y() += 0.5 * t.shape.b_max + 1.5;
        adj.shift.z() -= 3.0 * o.tooth_scale;
        adj.rotation += 20.0 * rot_sign;
        adj.tip += 8.0;
      }
      if (auto it = mo.adjust.find(fdi); it != mo.adjust.end()) {
        adj.rotation += it->second.rotation;
        adj.tip += it->second.tip;
        adj.torque += it->second.torque;
        adj.shift += it->second.shift;
      }
      t.applied = adj;

      const double torque = (upper ? kUpperTorque : kLowerTorque)[p - 1] + adj.torque;
      const double tip = (upper ? kUpperTip : kLowerTip)[p - 1] + adj.tip;
      const Vec2 tan = curve.tangent(s), buc = curve.buccal(s);
      Eigen::Matrix3d base;
      base.col(0) = Vec3(-side.sign * tan.x(), -side.sign * tan.y(), 0);  // mesial
      base.col(1) = Vec3(buc.x(), buc.y(), 0);
      base.col(2) = Vec3::UnitZ();
      t.axes = base * rot_y(tip * kDeg) * rot_x(-torque * kDeg) * rot_z(adj.rotation * kDeg);
      const Vec2 c = curve.point(s);
      const Vec3 shift = base * adj.shift;
      t.origin = Vec3(c.x(), c.y(), 0) + Vec3(shift.x(), shift.y(), 0);
      t.origin.z() = -t.shape.height * t.axes(2, 2) + spee(s) + shift.z();

      // The gum band follows the ideal cervical line (a missing tooth leaves a lower, resorbed ridge).
      const double ideal_z = -t.shape.height + spee(s);
      const bool missing = contains(mo.missing, fdi);
      knots.push_back({s, ideal_z + t.collar.margin - (missing ? 2.2 : 1.2), t.shape.b_cervical + 0.2,
                       t.shape.l_cervical + 0.2});
      if (missing) {
        layout.missing.push_back(fdi);
      } else {
        layout.teeth.push_back(std::move(t));
      }
    }
  }
  std::sort(layout.teeth.begin(), layout.teeth.end(),
            [](const ToothPlacement& a, const ToothPlacement& b) { return a.s < b.s; });
  std::sort(layout.missing.begin(), layout.missing.end());
  std::sort(knots.begin(), knots.end(), [](const BandKnot& a, const BandKnot& b) { return a.s < b.s; });
  // Tabulate the band every 0.25 mm over the curve (linear between the knots, constant past the ends).
  for (double s = -curve.half_length(); s <= curve.half_length(); s += 0.25) {
    size_t k = 0;
    while (k < knots.size() && knots[k].s < s) ++k;
    BandKnot v;
    if (k == 0) {
      v = knots.front();
    } else if (k == knots.size()) {
      v = knots.back();
    } else {
      const BandKnot& a = knots[k - 1];
      const BandKnot& b = knots[k];
      const double t = (s - a.s) / (b.s - a.s);
      v = {s, a.top + t * (b.top - a.top), a.buccal + t * (b.buccal - a.buccal),
           a.lingual + t * (b.lingual - a.lingual)};
    }
    layout.band_s.push_back(s);
    layout.band_top.push_back(v.top);
    layout.band_buccal.push_back(v.buccal);
    layout.band_lingual.push_back(v.lingual);
  }
  return layout;
}

}  // namespace orthoset
