#include "orthoset/segmentation/jaw_cues.hpp"

#include <algorithm>
#include <cmath>

namespace orthoset {

int front_narrow_pieces(const std::vector<FrontPiece>& pieces, double midline, const FrontPieceOptions& o) {
  int count = 0;
  for (const FrontPiece& p : pieces)
    count += std::abs(p.position - midline) < o.radius && p.top > -o.top_depth &&
             std::abs(p.offset) < o.max_offset && p.width >= o.min_width && p.width <= o.max_width;
  return count;
}

double quantile_extent(std::span<const double> s, std::span<const double> area, double lo, double hi) {
  if (s.empty()) return 0;
  std::vector<std::pair<double, double>> s_area(s.size());
  for (size_t i = 0; i < s.size(); ++i) s_area[i] = {s[i], area[i]};
  std::sort(s_area.begin(), s_area.end());
  double total = 0;
  for (const auto& sa : s_area) total += sa.second;
  double acc = 0, s_lo = s_area.front().first, s_hi = s_area.back().first;
  bool got_lo = false, got_hi = false;
  for (const auto& [sv, a] : s_area) {
    acc += a;
    if (!got_lo && acc >= lo * total) s_lo = sv, got_lo = true;
    if (!got_hi && acc >= hi * total) s_hi = sv, got_hi = true;
  }
  return s_hi - s_lo;
}

std::array<double, 3> incisal_profile(const Mesh& mesh, const CrownCurve& curve, double midline,
                                      const IncisalProfileOptions& o) {
  const double reach = o.edges.back();
  const int nbins = static_cast<int>(std::ceil(reach / o.bin));
  // Bins on both sides of the midline: [midline + k bin, midline + (k + 1) bin), k in [-nbins, nbins).
  std::vector<double> top(static_cast<size_t>(2 * nbins), -std::numeric_limits<double>::infinity());
  // Cheap rejection before the foot search: a vertex near the front lies within reach + band (+ slack) of
  // the curve's point at the midline.
  double x_mid = curve.x_apex;
  {
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < curve.arc.size(); ++i)
      if (std::abs(curve.arc[i] - midline) < best)
        best = std::abs(curve.arc[i] - midline), x_mid = curve.x_min + static_cast<double>(i) * curve.step;
  }
  const ArchFrame& fr = curve.frame;
  const Vec3 centre = fr.origin + x_mid * fr.lateral + curve.y(x_mid) * fr.anterior;
  const double cut = reach + o.band + 5.0;
  for (const Vec3& p : mesh.positions) {
    const Vec3 d = p - centre;
    const double planar = (d - d.dot(fr.occlusal) * fr.occlusal).norm();
    if (planar > cut) continue;
    const auto [s, off] = curve.locate(p);
    if (std::abs(off) > o.band) continue;
    const int k = static_cast<int>(std::floor((s - midline) / o.bin));
    if (k < -nbins || k >= nbins) continue;
    double& t = top[static_cast<size_t>(k + nbins)];
    t = std::max(t, fr.local(p).z());
  }
  double highest = -std::numeric_limits<double>::infinity();
  for (double t : top) highest = std::max(highest, t);
  std::array<double, 3> out{-3.0, -3.0, -3.0};
  for (size_t span = 0; span < 3; ++span) {
    std::vector<double> v;
    for (int k = -nbins; k < nbins; ++k) {
      const double dist = std::abs((k + 0.5) * o.bin);
      const double t = top[static_cast<size_t>(k + nbins)];
      if (dist >= o.edges[span] && dist < o.edges[span + 1] && std::isfinite(t)) v.push_back(t - highest);
    }
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    double m = v[v.size() / 2];
    if (v.size() % 2 == 0) {
      const double below =
          *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2));
      m = 0.5 * (m + below);
    }
    out[span] = m;
  }
  return out;
}

}  // namespace orthoset
