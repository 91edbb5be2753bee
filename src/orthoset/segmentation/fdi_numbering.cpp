#include "orthoset/segmentation/fdi_numbering.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace orthoset {
namespace {

/// Positions 1..8 for teeth at distances d (ascending) with widths w; returns the positions.
std::vector<int> number_side(const std::vector<double>& d, const std::vector<double>& w, const CrownWidths& W,
                             const NumberingOptions& o) {
  const size_t n = d.size();
  if (n == 0) return {};
  std::array<double, 8> c{};
  double acc = 0;
  for (size_t p = 0; p < 8; ++p) c[p] = acc + W[p] / 2, acc += W[p];
  const double inf = std::numeric_limits<double>::infinity();
  double best_total = inf;
  std::vector<int> best(n, 0);
  for (double k = 0.85; k <= 1.151; k += 0.01) {
    // dp[i][p]: best cost with tooth i at position p
    std::vector<std::array<double, 8>> dp(n);
    std::vector<std::array<int, 8>> from(n);
    for (size_t i = 0; i < n; ++i)
      for (size_t p = 0; p < 8; ++p) {
        const double cost = std::abs(d[i] - k * c[p]) + o.width_weight * std::abs(w[i] - k * W[p]);
        dp[i][p] = inf;
        if (i == 0) {
          dp[i][p] = cost;
          continue;
        }
        for (size_t q = 0; q < p; ++q)
          if (dp[i - 1][q] + cost < dp[i][p])
            dp[i][p] = dp[i - 1][q] + cost, from[i][p] = static_cast<int>(q);
      }
    size_t bp = 0;
    for (size_t p = 1; p < 8; ++p)
      if (dp[n - 1][p] < dp[n - 1][bp]) bp = p;
    if (dp[n - 1][bp] < best_total) {
      best_total = dp[n - 1][bp];
      int p = static_cast<int>(bp);
      for (size_t i = n; i-- > 0;) {
        best[i] = p + 1;
        p = from[i][static_cast<size_t>(p)];
      }
    }
  }
  if (!std::isfinite(best_total)) {  // more than 8 teeth on a side: number in order, clamp
    for (size_t i = 0; i < n; ++i) best[i] = static_cast<int>(std::min<size_t>(i + 1, 8));
  }
  return best;
}

}  // namespace

std::vector<int> number_side_by_spacing(const std::vector<Vec3>& centroids, const Vec3& midline,
                                        const Vec3& occlusal, Jaw jaw, const SpacingNumberingOptions& o) {
  return fit_side_by_spacing(centroids, midline, occlusal, jaw, o).positions;
}

SpacingNumbering fit_side_by_spacing(const std::vector<Vec3>& centroids, const Vec3& midline,
                                     const Vec3& occlusal, Jaw jaw, const SpacingNumberingOptions& o) {
  const size_t n = centroids.size();
  if (n == 0 || n > 8) return {{}, std::numeric_limits<double>::infinity()};
  const CrownWidths& W = mean_crown_widths(jaw);
  std::array<double, 9> centre{};  // mm from the midline, positions 1..8
  double acc = 0;
  for (size_t p = 1; p <= 8; ++p) centre[p] = acc + W[p - 1] / 2, acc += W[p - 1];
  const Vec3 up = occlusal.normalized();
  auto planar = [&](const Vec3& d) { return (d - d.dot(up) * up).norm(); };
  std::vector<double> gap(n);  // mm: from the midline (i = 0) or from the previous tooth
  for (size_t i = 0; i < n; ++i) gap[i] = planar(centroids[i] - (i == 0 ? midline : centroids[i - 1]));
  const double inf = std::numeric_limits<double>::infinity();
  double best = inf;
  std::vector<int> out;
  std::vector<std::array<double, 9>> dp(n);
  std::vector<std::array<size_t, 9>> from(n);
  for (double k = o.min_scale; k <= o.max_scale + 1e-9; k += std::max(o.scale_step, 1e-3)) {
    for (auto& row : dp) row.fill(inf);
    for (size_t p = 1; p <= 8; ++p)
      if (o.first_position <= 0 || static_cast<int>(p) == o.first_position)
        dp[0][p] = std::abs(gap[0] - k * centre[p]) + o.skip_cost * static_cast<double>(p - 1);
    for (size_t i = 1; i < n; ++i)
      for (size_t p = 2; p <= 8; ++p)
        for (size_t r = 1; r < p; ++r) {
          const double c = dp[i - 1][r] + std::abs(gap[i] - k * (centre[p] - centre[r])) +
                           o.skip_cost * static_cast<double>(p - r - 1);
          if (c < dp[i][p]) dp[i][p] = c, from[i][p] = r;
        }
    size_t bp = 1;
    for (size_t p = 1; p <= 8; ++p)
      if (dp[n - 1][p] < dp[n - 1][bp]) bp = p;
    if (dp[n - 1][bp] < best) {
      best = dp[n - 1][bp];
      out.assign(n, 0);
      for (size_t i = n; i-- > 0;) {
        out[i] = static_cast<int>(bp);
        if (i > 0) bp = from[i][bp];
      }
    }
  }
  if (!std::isfinite(best)) return {{}, best};
  return {out, best};
}

double spacing_cost(const std::vector<Vec3>& centroids, const Vec3& midline, const Vec3& occlusal, Jaw jaw,
                    const std::vector<int>& positions, const SpacingNumberingOptions& o) {
  const double inf = std::numeric_limits<double>::infinity();
  const size_t n = centroids.size();
  if (n == 0 || positions.size() != n) return inf;
  for (size_t i = 0; i < n; ++i)
    if (positions[i] < 1 || positions[i] > 8 || (i > 0 && positions[i] <= positions[i - 1])) return inf;
  const CrownWidths& W = mean_crown_widths(jaw);
  std::array<double, 9> centre{};  // mm from the midline, positions 1..8 (0: the midline)
  double acc = 0;
  for (size_t p = 1; p <= 8; ++p) centre[p] = acc + W[p - 1] / 2, acc += W[p - 1];
  const Vec3 up = occlusal.normalized();
  auto planar = [&](const Vec3& d) { return (d - d.dot(up) * up).norm(); };
  double best = inf;
  for (double k = o.min_scale; k <= o.max_scale + 1e-9; k += std::max(o.scale_step, 1e-3)) {
    double cost = 0;
    int before = 0;
    for (size_t i = 0; i < n; ++i) {
      const auto p = static_cast<size_t>(positions[i]);
      const double gap = planar(centroids[i] - (i == 0 ? midline : centroids[i - 1]));
      cost += std::abs(gap - k * (centre[p] - centre[static_cast<size_t>(before)])) +
              o.skip_cost * static_cast<double>(positions[i] - before - 1);
      before = positions[i];
    }
    best = std::min(best, cost);
  }
  return best;
}

Jaw detect_jaw(const std::vector<ToothPlace>& teeth) {
  const ToothPlace *pos = nullptr, *neg = nullptr;
  for (const auto& t : teeth) {
    if (t.arch_position >= 0 && (!pos || t.arch_position < pos->arch_position)) pos = &t;
    if (t.arch_position < 0 && (!neg || t.arch_position > neg->arch_position)) neg = &t;
  }
  if (!pos || !neg) return Jaw::kUnknown;
  return (pos->centroid - neg->centroid).norm() < 6.9 ? Jaw::kLower : Jaw::kUpper;
}

Numbering number_teeth(const std::vector<ToothPlace>& teeth, Jaw jaw, const NumberingOptions& options) {
  Numbering out;
  out.fdi.assign(teeth.size(), 0);
  if (teeth.empty()) return out;
  out.jaw = jaw == Jaw::kUnknown ? detect_jaw(teeth) : jaw;
  if (out.jaw == Jaw::kUnknown) out.jaw = Jaw::kUpper;
  const bool upper = out.jaw == Jaw::kUpper;
  const CrownWidths& W = mean_crown_widths(out.jaw);
  // +lateral is the patient's right for the lower jaw, the left for the upper (see header).
  const int quad_pos = upper ? 2 : 4, quad_neg = upper ? 1 : 3;
  for (int side = 0; side < 2; ++side) {
    std::vector<size_t> idx;
    for (size_t i = 0; i < teeth.size(); ++i)
      if ((teeth[i].arch_position >= 0) == (side == 0)) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
      return std::abs(teeth[a].arch_position) < std::abs(teeth[b].arch_position);
    });
    std::vector<double> d, w;
    for (size_t i : idx) d.push_back(std::abs(teeth[i].arch_position)), w.push_back(teeth[i].width);
    const auto pos = number_side(d, w, W, options);
    for (size_t j = 0; j < idx.size(); ++j) out.fdi[idx[j]] = (side == 0 ? quad_pos : quad_neg) * 10 + pos[j];
  }
  return out;
}

}  // namespace orthoset
