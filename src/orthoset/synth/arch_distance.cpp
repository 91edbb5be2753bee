#include "orthoset/synth/arch_distance.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace orthoset {

ArchDistanceGrid::ArchDistanceGrid(const ArchCurve& curve, double radius, double cell)
    : cell_(cell), radius_(radius) {
  // The full curve as a polyline with 0.5 mm segments, s ascending.
  constexpr double kSeg = 0.5;
  const double len = curve.half_length();
  const int n = static_cast<int>(std::ceil(2 * len / kSeg));
  std::vector<Vec2> p(static_cast<size_t>(n) + 1);
  std::vector<double> s(static_cast<size_t>(n) + 1);
  double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
  for (int i = 0; i <= n; ++i) {
    s[static_cast<size_t>(i)] = -len + 2 * len * i / n;
    p[static_cast<size_t>(i)] = curve.point(s[static_cast<size_t>(i)]);
    xmin = std::min(xmin, p[static_cast<size_t>(i)].x());
    xmax = std::max(xmax, p[static_cast<size_t>(i)].x());
    ymin = std::min(ymin, p[static_cast<size_t>(i)].y());
    ymax = std::max(ymax, p[static_cast<size_t>(i)].y());
  }
  x0_ = xmin - radius;
  y0_ = ymin - radius;
  nx_ = static_cast<int>(std::ceil((xmax - xmin + 2 * radius) / cell)) + 1;
  ny_ = static_cast<int>(std::ceil((ymax - ymin + 2 * radius) / cell)) + 1;
  const size_t total = static_cast<size_t>(nx_) * static_cast<size_t>(ny_);
  s_.assign(total, 0.0f);
  d_.assign(total, static_cast<float>(radius));
  tbb::parallel_for(0, ny_, [&](int j) {
    const double y = y0_ + j * cell_;
    std::vector<double> best(static_cast<size_t>(nx_), radius * radius);
    for (int k = 0; k < n; ++k) {
      const Vec2& a = p[static_cast<size_t>(k)];
      const Vec2& b = p[static_cast<size_t>(k) + 1];
      if (std::min(a.y(), b.y()) - radius > y || std::max(a.y(), b.y()) + radius < y) continue;
      const Vec2 ab = b - a;
      const double l2 = ab.squaredNorm();
      const int i0 = std::max(0, static_cast<int>((std::min(a.x(), b.x()) - radius - x0_) / cell_));
      const int i1 = std::min(nx_ - 1, static_cast<int>((std::max(a.x(), b.x()) + radius - x0_) / cell_) + 1);
      for (int i = i0; i <= i1; ++i) {
        const Vec2 q(x0_ + i * cell_, y);
        const double t = std::clamp((q - a).dot(ab) / l2, 0.0, 1.0);
        const Vec2 c = a + t * ab;
        const double dist2 = (q - c).squaredNorm();
        if (dist2 < best[static_cast<size_t>(i)]) {
          best[static_cast<size_t>(i)] = dist2;
          const size_t idx = static_cast<size_t>(j) * static_cast<size_t>(nx_) + static_cast<size_t>(i);
          const double cross = ab.x() * (q.y() - a.y()) - ab.y() * (q.x() - a.x());
          d_[idx] = static_cast<float>(cross >= 0 ? std::sqrt(dist2) : -std::sqrt(dist2));
          s_[idx] = static_cast<float>(s[static_cast<size_t>(k)] +
                                       t * (s[static_cast<size_t>(k) + 1] - s[static_cast<size_t>(k)]));
        }
      }
    }
  });
}

ArchCoordinates ArchDistanceGrid::at(double x, double y) const noexcept {
  const double fx = (x - x0_) / cell_, fy = (y - y0_) / cell_;
  if (!(fx >= 0 && fy >= 0 && fx < nx_ - 1 && fy < ny_ - 1)) {
    // Outside the grid: farther than `radius` from the curve; s is irrelevant there.
    const double ox = std::max({x0_ - x, 0.0, x - (x0_ + (nx_ - 1) * cell_)});
    const double oy = std::max({y0_ - y, 0.0, y - (y0_ + (ny_ - 1) * cell_)});
    return {0.0, radius_ + std::hypot(ox, oy)};
  }
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const double tx = fx - i, ty = fy - j;
  const size_t k = static_cast<size_t>(j) * static_cast<size_t>(nx_) + static_cast<size_t>(i);
  const size_t nx = static_cast<size_t>(nx_);
  auto lerp2 = [&](const std::vector<float>& v) {
    return (1 - ty) * ((1 - tx) * v[k] + tx * v[k + 1]) + ty * ((1 - tx) * v[k + nx] + tx * v[k + nx + 1]);
  };
  return {lerp2(s_), lerp2(d_)};
}

}  // namespace orthoset
