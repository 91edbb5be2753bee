#include "orthoset/gum/gum_deformer.hpp"

#include <algorithm>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

template <class Options>
Options with_flags(Options o, std::span<const char> flags) {
  if (o.border_flags.empty()) o.border_flags = flags;
  return o;
}

}  // namespace

GumDeformer::GumDeformer(const Mesh& arch, const ArchParts& parts, GumWeights weights,
                         const GumDeformerOptions& options)
    : GumDeformer(arch, parts, std::move(weights), options,
                  options.border_flags.empty() ? std::span<const char>(scan_border_flags(arch))
                                               : options.border_flags) {}

GumDeformer::GumDeformer(const Mesh& arch, const ArchParts& parts, GumWeights weights,
                         const GumDeformerOptions& options, std::span<const char> border_flags)
    : morph_(arch, parts, std::move(weights)),
      feasibility_(arch, parts, morph_.weights(), with_flags(options.feasibility, border_flags)),
      relaxer_(arch, parts, morph_.weights(), with_flags(options.relax, border_flags)),
      ramp_(options.release_ramp),
      rest_(arch.positions.begin(), arch.positions.end()) {
  if (!(options.release_ramp >= 0.0)) throw InvalidInput("gum deformer: release_ramp must be >= 0");
  released_.reserve(parts.teeth.size());
}

GumUpdateResult GumDeformer::update(std::span<const Eigen::Isometry3d> motions,
                                    std::span<Vec3> positions) noexcept {
  GumUpdateResult r;
  released_.clear();
  if (!morph_.apply(motions, positions)) return r;
  r.ok = true;
  r.fixed_border = feasibility_.check(motions);
  const double limit = feasibility_.limit();
  if (!r.fixed_border.feasible) {
    for (size_t t = 0; t < motions.size(); ++t) {
      if (motions[t].isApprox(Eigen::Isometry3d::Identity(), 1e-12)) continue;
      const BorderPass p = feasibility_.tooth_pass(static_cast<int>(t), motions[t]);
      if (!(p.pass > limit) || morph_.release_border(static_cast<int>(t)).empty()) continue;
      ReleasedBorder b;
      b.tooth = static_cast<int>(t);
      b.fixed = p;
      b.share = ramp_ > 0.0 ? std::min(1.0, (p.pass - limit) / ramp_) : 1.0;
      morph_.add_border_release(b.tooth, motions[t], b.share, positions);
      released_.push_back(b);  // within the reserved capacity: one per tooth
    }
    r.feasible = true;
    for (size_t t = 0; t < motions.size() && r.feasible; ++t) {
      if (motions[t].isApprox(Eigen::Isometry3d::Identity(), 1e-12)) continue;
      r.feasible = !(feasibility_.tooth_pass(static_cast<int>(t), positions).pass > limit);
    }
    for (ReleasedBorder& b : released_) {
      b.released = feasibility_.tooth_pass(b.tooth, std::span<const Vec3>(positions));
      for (int v : morph_.release_border(b.tooth)) {
        const double shift = (positions[static_cast<size_t>(v)] - rest_[static_cast<size_t>(v)]).norm();
        b.border_vertices += shift > 0.0;
        b.max_shift = std::max(b.max_shift, shift);
      }
    }
  }
  r.released = released_;
  // In a move still infeasible the relaxer would trade the forced flips for self-intersections: not run.
  if (r.feasible) {
    r.relax = relaxer_.relax(motions, positions);
    // The release can press the gum between the margin and the cut edge over itself without flipping a face.
    r.crossings_unchecked = r.relax.crossings_unchecked;
    for (const ReleasedBorder& b : released_) {
      const int left = relaxer_.untangle(morph_.release_vertices(b.tooth), positions);
      r.crossings_left += std::max(left, 0);
      r.crossings_unchecked = r.crossings_unchecked || left < 0;
    }
  }
  return r;
}

}  // namespace orthoset
