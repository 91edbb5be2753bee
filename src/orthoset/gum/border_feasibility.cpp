#include "orthoset/gum/border_feasibility.hpp"

#include <cmath>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {

BorderFeasibility::BorderFeasibility(const Mesh& arch, const ArchParts& parts, const GumWeights& weights,
                                     const BorderFeasibilityOptions& options)
    : options_(options), num_vertices_(arch.positions.size()) {
  if (parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput("border feasibility: the segmentation does not belong to this arch");
  }
  if (!(options.reach > 0.0) || !(options.spacing >= 0.0) || !(options.min_band_share >= 0.0) ||
      !(options.min_band_share < 1.0)) {
    throw InvalidInput("border feasibility: reach must be > 0 mm, spacing >= 0 mm, min_band_share in [0, 1)");
  }
  const size_t n = arch.positions.size();
  std::vector<char> moves(n, 0);
  for (int v : weights.vertex) {
    if (v >= 0 && static_cast<size_t>(v) < n) moves[static_cast<size_t>(v)] = 1;
  }
  std::vector<char> storage;
  const std::span<const char> flags = detail::border_flags_or_computed(arch, options.border_flags, storage);
  std::vector<Vec3> border;
  std::vector<int> border_vertex;
  detail::SpacedSet thin(options.spacing);
  for (size_t v = 0; v < n; ++v) {
    if (flags[v] != 1 || parts.vertex_tooth[v] >= 0 || moves[v] ||
        !thin.add(arch.positions[v], options.spacing))
      continue;
    border.push_back(arch.positions[v]);
    border_vertex.push_back(static_cast<int>(v));
  }
  options_.border_flags = {};  // not kept: only valid during the construction
  const detail::PointGrid grid(border, options.reach);
  offset_.push_back(0);
  for (const ToothPart& tooth : parts.teeth) {
    detail::SpacedSet kept(options.spacing);
    for (int m : tooth.margin) {
      const Vec3& q = arch.positions[static_cast<size_t>(m)];
      if (!kept.add(q, options.spacing)) continue;
      grid.for_each_within(q, [&](int i, double r) {
        if (!(r > 1e-9)) return;
        margin_.push_back(m);
        border_.push_back(border_vertex[static_cast<size_t>(i)]);
        margin_pos_.push_back(q);
        e_.push_back(border[static_cast<size_t>(i)] - q);
      });
    }
    offset_.push_back(static_cast<int>(margin_.size()));
  }
}

template <class Advance>
BorderPass BorderFeasibility::worst_pair(int t, Advance&& advance) const noexcept {
  BorderPass worst;
  worst.tooth = t;
  for (int k = offset_[static_cast<size_t>(t)]; k < offset_[static_cast<size_t>(t) + 1]; ++k) {
    const auto i = static_cast<size_t>(k);
    const double e2 = e_[i].squaredNorm();
    const double pass = advance(i).dot(e_[i]) / e2;
    if (pass > worst.pass) {
      const double band = std::sqrt(e2);
      worst = {t, pass, band, pass * band, margin_[i], border_[i]};
    }
  }
  return worst;
}

BorderPass BorderFeasibility::tooth_pass(int t, const Eigen::Isometry3d& m) const noexcept {
  if (t < 0 || static_cast<size_t>(t) + 1 >= offset_.size()) return BorderPass{t};
  return worst_pair(t, [&](size_t i) -> Vec3 { return m * margin_pos_[i] - margin_pos_[i]; });
}

BorderPass BorderFeasibility::tooth_pass(int t, std::span<const Vec3> positions) const noexcept {
  if (t < 0 || static_cast<size_t>(t) + 1 >= offset_.size() || positions.size() != num_vertices_)
    return BorderPass{t};
  return worst_pair(t, [&](size_t i) -> Vec3 {
    return (positions[static_cast<size_t>(margin_[i])] - margin_pos_[i]) -
           (positions[static_cast<size_t>(border_[i])] - (margin_pos_[i] + e_[i]));
  });
}

MoveFeasibility BorderFeasibility::check(std::span<const Eigen::Isometry3d> motions) const noexcept {
  MoveFeasibility out;
  if (motions.size() + 1 != offset_.size()) return out;
  for (size_t t = 0; t < motions.size(); ++t) {
    if (motions[t].isApprox(Eigen::Isometry3d::Identity(), 1e-12)) continue;
    const BorderPass p = tooth_pass(static_cast<int>(t), motions[t]);
    if (p.pass > out.worst.pass) out.worst = p;
  }
  out.feasible = !(out.worst.pass > limit());
  return out;
}

}  // namespace orthoset
