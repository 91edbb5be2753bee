#include "orthoset/synth/tooth_shapes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "orthoset/mesh/error.hpp"
#include "orthoset/synth/smooth_ops.hpp"

namespace orthoset {
namespace {

// Wheeler's Dental Anatomy, mean crown measurements (mm): MD, MD cervical, BL, BL cervical, height.
constexpr std::array<ToothDimensions, 8> kUpper = {{
    {8.5, 7.0, 7.0, 6.0, 10.5},    // central incisor
    {6.5, 5.0, 6.0, 5.0, 9.0},     // lateral incisor
    {7.5, 5.5, 8.0, 7.0, 10.0},    // canine
    {7.0, 5.0, 9.0, 8.0, 8.5},     // first premolar
    {6.5, 5.0, 9.0, 8.0, 8.5},     // second premolar
    {10.0, 8.0, 11.0, 10.0, 7.5},  // first molar
    {9.0, 7.0, 11.0, 10.0, 7.0},   // second molar
    {8.5, 6.5, 10.0, 9.5, 6.5},    // third molar
}};
constexpr std::array<ToothDimensions, 8> kLower = {{
    {5.0, 3.5, 6.0, 5.3, 9.0},
    {5.5, 4.0, 6.5, 5.8, 9.5},
    {7.0, 5.5, 7.5, 7.0, 11.0},
    {7.0, 5.0, 7.5, 6.5, 8.5},
    {7.0, 5.0, 8.0, 7.0, 8.0},
    {11.0, 9.0, 10.5, 9.0, 7.5},
    {10.5, 8.0, 10.0, 9.0, 7.0},
    {10.0, 7.5, 9.5, 9.0, 7.0},
}};

// A half-width profile over the crown height: c0 at the cervical line, cm at zm (its maximum), ct at the
// top; ease-out from the cervix to the maximum (zero slope at the maximum), then ease-in (convex) or
// ease-out (concave, the shovel of an incisor's lingual face) to the top. Below the cervix the root tapers.
struct Profile {
  double c0, cm, ct, zm, height;
  bool concave_top;
};

struct ValueSlope {
  double v, dv;  // value (mm) and derivative by z
};

ValueSlope eval_profile(const Profile& p, double z) {
  constexpr double kRootTaper = 0.12;  // mm of half-width lost per mm of root
  const double zm = p.zm * p.height;
  if (z <= 0) {
    const double v = p.c0 + kRootTaper * z;
    const double floor = 0.45 * p.c0;
    return v > floor ? ValueSlope{v, kRootTaper} : ValueSlope{floor, 0};
  }
  if (z < zm) {
    const double t = z / zm;
    return {p.c0 + (p.cm - p.c0) * (1 - (1 - t) * (1 - t)), (p.cm - p.c0) * 2 * (1 - t) / zm};
  }
  if (z < p.height) {
    const double span = p.height - zm;
    const double t = (z - zm) / span;
    if (p.concave_top)
      return {p.cm + (p.ct - p.cm) * (1 - (1 - t) * (1 - t)), (p.ct - p.cm) * 2 * (1 - t) / span};
    return {p.cm + (p.ct - p.cm) * t * t, (p.ct - p.cm) * 2 * t / span};
  }
  return {p.ct, 0};
}

struct Height {
  double t, tx, ty;  // occlusal height field (mm) and its gradient
};

Height occlusal_height(const CrownShape& s, double x, double y) {
  Height h{s.height - s.fossa - s.table_offset, 0, 0};
  for (int i = 0; i < s.num_cusps; ++i) {
    const Cusp& c = s.cusps[static_cast<size_t>(i)];
    const double dx = x - c.x, dy = y - c.y;
    const double inv = 1.0 / (2 * c.radius * c.radius);
    const double e = c.height * std::exp(-(dx * dx + dy * dy) * inv);
    h.t += e;
    h.tx -= 2 * dx * inv * e;
    h.ty -= 2 * dy * inv * e;
  }
  if (s.fossa > 0) {  // marginal ridges along the mesial and distal rims of the occlusal table
    const double u = x / s.a_top;
    const double u4 = std::min(1.0, u * u * u * u);
    h.t += 0.35 * s.fossa * u4;
    if (u * u * u * u < 1) h.tx += 0.35 * s.fossa * 4 * u * u * u / s.a_top;
  }
  if (s.tip_slope > 0) {  // canine: two cusp ridges falling from the tip, and the labial/lingual fall-off
    constexpr double kEps = 0.6;
    const double dx = x - s.tip_x;
    const double r = std::sqrt(dx * dx + kEps * kEps);
    h.t -= s.tip_slope * (r - kEps);
    h.tx -= s.tip_slope * dx / r;
    h.t -= 0.12 * y * y;
    h.ty -= 0.24 * y;
  }
  if (s.corner_drop_mesial > 0 || s.corner_drop_distal > 0) {  // incisors: rounded incisal corners
    const double u = x / s.a_top;
    const double drop = u > 0 ? s.corner_drop_mesial : s.corner_drop_distal;
    h.t -= drop * u * u * u * u;
    h.tx -= drop * 4 * u * u * u / s.a_top;
    h.t -= 0.05 * y * y;
    h.ty -= 0.1 * y;
  }
  return h;
}

}  // namespace

ToothDimensions standard_tooth_dimensions(Jaw jaw, int position) {
  if (position < 1 || position > 8) {
    throw InvalidInput(fmt::format("tooth position {} is not an FDI position 1..8", position));
  }
  if (jaw == Jaw::kUpper) return kUpper[static_cast<size_t>(position - 1)];
  if (jaw == Jaw::kLower) return kLower[static_cast<size_t>(position - 1)];
  throw InvalidInput("standard_tooth_dimensions: the jaw must be upper or lower");
}

std::string_view tooth_type_name(int position) {
  static constexpr std::array<std::string_view, 8> kNames = {
      "central incisor", "lateral incisor", "canine",       "first premolar",
      "second premolar", "first molar",     "second molar", "third molar"};
  return position >= 1 && position <= 8 ? kNames[static_cast<size_t>(position - 1)] : "unknown";
}

CrownShape make_crown_shape(Jaw jaw, int position, double scale) {
  if (!(scale > 0.3 && scale < 3))
    throw InvalidInput(fmt::format("tooth scale {} is outside (0.3, 3)", scale));
  const ToothDimensions d = standard_tooth_dimensions(jaw, position);
  CrownShape s;
  s.position = position;
  s.jaw = jaw;
  s.height = d.crown_height * scale;
  s.root_length = 5.0 * scale;
  const double md = d.mesiodistal * scale, mdc = d.mesiodistal_cervical * scale;
  const double bl = d.buccolingual * scale, blc = d.buccolingual_cervical * scale;
  const bool upper = jaw == Jaw::kUpper;
  s.a_cervical = 0.5 * mdc;
  s.a_max = 0.5 * md;
  s.b_cervical = s.l_cervical = 0.5 * blc;
  s.b_max = s.l_max = 0.5 * bl;
  if (position <= 2) {  // incisors: blade with a thin incisal edge, labial convex, lingual shovel
    s.exponent = 2.3;
    s.a_max_at = 0.72;
    s.a_top = 0.96 * s.a_max;
    s.b_max_at = 0.22;
    s.l_max_at = 0.2;
    s.b_top = 0.55 * scale;
    s.l_top = 0.45 * scale;
    s.edge_rounding = 0.5 * scale;
    s.corner_drop_mesial = (position == 1 ? 0.5 : 0.9) * scale;
    s.corner_drop_distal = (position == 1 ? 1.1 : 1.8) * scale;
    if (!upper) s.corner_drop_mesial = s.corner_drop_distal = 0.4 * scale;
  } else if (position == 3) {  // canine: one pointed cusp, mesial ridge shorter than distal
    s.exponent = 2.1;
    s.a_max_at = 0.62;
    s.a_top = 0.88 * s.a_max;
    s.b_max_at = 0.3;
    s.l_max_at = 0.25;
    s.b_top = 1.3 * scale;
    s.l_top = 1.1 * scale;
    s.edge_rounding = 0.6 * scale;
    s.tip_x = 0.1 * s.a_max;
    s.tip_slope = 0.55;
  } else {  // premolars and molars: an occlusal table with cusps around a fossa
    const bool molar = position >= 6;
    s.exponent = molar ? 2.8 : 2.3;
    s.a_max_at = molar ? 0.55 : 0.6;
    s.a_top = (molar ? 0.86 : 0.82) * s.a_max;
    s.b_max_at = 0.3;
    s.l_max_at = molar ? 0.45 : 0.35;
    s.b_top = (molar ? 0.84 : 0.78) * s.b_max;
    s.l_top = (molar ? 0.84 : 0.72) * s.l_max;
    s.edge_rounding = (molar ? 1.0 : 0.8) * scale;
    s.fossa = (molar ? 2.2 : 2.0) * scale;
    const double a = s.a_top, b = s.b_top, l = s.l_top, f = s.fossa;
    auto cusp = [&](double x, double y, double dh, double r) {
      s.cusps[static_cast<size_t>(s.num_cusps++)] = Cusp{x, y, f + dh * scale, r * scale};
    };
    if (!molar) {
      const double ling = upper ? (position == 4 ? -0.5 : -0.2) : (position == 4 ? -1.8 : -0.7);
      cusp(0.05 * a, 0.45 * b, 0.0, 1.5);
      cusp(0.0, -0.45 * l, ling, 1.4);
    } else if (upper) {
      cusp(0.55 * a, 0.6 * b, 0.0, 1.6);                           // mesio-buccal
      cusp(-0.55 * a, 0.6 * b, -0.2, 1.5);                         // disto-buccal
      cusp(0.45 * a, -0.55 * l, 0.2, 1.8);                         // mesio-palatal (largest)
      cusp(-0.6 * a, -0.6 * l, position == 6 ? -0.5 : -1.0, 1.4);  // disto-palatal
    } else if (position == 6) {
      cusp(0.6 * a, 0.6 * b, 0.0, 1.45);      // mesio-buccal
      cusp(-0.05 * a, 0.65 * b, -0.1, 1.45);  // disto-buccal
      cusp(-0.72 * a, 0.35 * b, -0.5, 1.2);   // distal
      cusp(0.55 * a, -0.6 * l, 0.2, 1.6);     // mesio-lingual
      cusp(-0.45 * a, -0.6 * l, 0.1, 1.6);    // disto-lingual
    } else {
      cusp(0.55 * a, 0.6 * b, 0.0, 1.6);
      cusp(-0.55 * a, 0.6 * b, -0.2, 1.6);
      cusp(0.55 * a, -0.6 * l, 0.2, 1.6);
      cusp(-0.55 * a, -0.6 * l, 0.0, 1.6);
    }
    // Overlapping cusps add up: lower the table so that the highest cusp tip is at the crown height.
    double highest = -1e9;
    for (int i = 0; i < s.num_cusps; ++i) {
      const Cusp& c = s.cusps[static_cast<size_t>(i)];
      highest = std::max(highest, occlusal_height(s, c.x, c.y).t);
    }
    s.table_offset = highest - s.height;
  }
  return s;
}

namespace {

// Distance-like field of the superellipse side wall at the point's height (ignores the occlusal cap).
double side_distance(const CrownShape& s, const Vec3& p) {
  const double x = p.x(), y = p.y(), z = p.z();
  const ValueSlope a = eval_profile({s.a_cervical, s.a_max, s.a_top, s.a_max_at, s.height, false}, z);
  const ValueSlope b = y >= 0 ? eval_profile({s.b_cervical, s.b_max, s.b_top, s.b_max_at, s.height, false}, z)
                              : eval_profile({s.l_cervical, s.l_max, s.l_top, s.l_max_at, s.height,
                                              s.position <= 2 && s.jaw == Jaw::kUpper},
                                             z);
  // Superellipse "radius" r(x, y, z) = (|x/a|^n + |y/b|^n)^(1/n); distance ~ (r - 1) / |grad r|.
  const double n = s.exponent;
  const double u = std::abs(x) / a.v, v = std::abs(y) / b.v;
  const double un = std::pow(u, n), vn = std::pow(v, n);
  const double sum = un + vn;
  if (sum < 1e-12) return -std::min(a.v, b.v);
  const double r = std::pow(sum, 1.0 / n);
  const double k = r / sum;  // r^(1-n)
  const double gx = u > 0 ? k * un / u / a.v : 0.0;
  const double gy = v > 0 ? k * vn / v / b.v : 0.0;
  const double gz = -k * (un * a.dv / a.v + vn * b.dv / b.v);
  const double g = std::sqrt(gx * gx + gy * gy + gz * gz);
  return (r - 1) / std::max(g, 1e-9);
}

double crown_from_side(const CrownShape& s, const Vec3& p, double side) {
  const Height t = occlusal_height(s, p.x(), p.y());
  const double top = (p.z() - t.t) / std::sqrt(1 + t.tx * t.tx + t.ty * t.ty);
  const double bottom = -(p.z() + s.root_length);
  return smooth_max(smooth_max(side, top, s.edge_rounding), bottom, 1.0);
}

}  // namespace

double crown_distance(const CrownShape& s, const Vec3& p) {
  return crown_from_side(s, p, side_distance(s, p));
}

CrownFields crown_fields(const CrownShape& s, const Vec3& p, const GumCollar& c) {
  const double side = side_distance(s, p);
  CrownFields f;
  f.crown = crown_from_side(s, p, side);
  const double u = p.x() / s.a_cervical;
  const double m = u * u < 1 ? c.margin + c.papilla * u * u : c.margin + c.papilla;
  const double dm = u * u < 1 ? 2 * c.papilla * u / s.a_cervical : 0.0;
  const double top = (p.z() - m) / std::sqrt(1 + dm * dm);
  f.collar = smooth_max(smooth_max(side - c.thickness, top, 0.8), -(p.z() + c.depth), 1.0);
  return f;
}

double bounding_radius(const CrownShape& s) {
  const double a = std::max({s.a_cervical, s.a_max, s.a_top});
  const double b = std::max({s.b_cervical, s.b_max, s.b_top, s.l_cervical, s.l_max, s.l_top});
  const double h = 0.5 * s.height + s.root_length;
  return std::sqrt(a * a + b * b + h * h) + 0.5;
}

}  // namespace orthoset
