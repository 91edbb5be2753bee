#include "orthoset/gum/blend_anchors.hpp"

#include <algorithm>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

constexpr double kRadius = 8.0;  // mm; distance queries look no farther (the RBF support)

// Margin points of `parts` thinned to 0.2 mm (distances to them are then exact to 0.1 mm), with their tooth.
detail::MarginPoints thinned_margins(const Mesh& arch, const ArchParts& parts) {
  const detail::MarginPoints all = detail::margin_points(arch, parts);
  detail::MarginPoints out;
  detail::SpacedSet kept(0.2);
  for (size_t i = 0; i < all.position.size(); ++i) {
    if (!kept.add(all.position[i])) continue;
    out.position.push_back(all.position[i]);
    out.tooth.push_back(all.tooth[i]);
  }
  return out;
}

void papilla_anchors(const Mesh& arch, const ArchParts& cut, const ArchParts& widened, double spacing,
                     std::vector<BlendAnchor>& out) {
  const detail::MarginPoints cm = thinned_margins(arch, cut);
  const detail::PointGrid cut_grid(cm.position, kRadius);
  const detail::MarginPoints wm = thinned_margins(arch, widened);
  const detail::PointGrid new_grid(wm.position, kRadius);
  const detail::PointGrid near_margin(wm.position, spacing);  // the RBF keeps no blend anchor this close
  detail::SpacedSet kept(spacing);
  for (size_t v = 0; v < arch.positions.size(); ++v) {
    const int t = cut.vertex_tooth[v];
    if (t < 0 || widened.vertex_tooth[v] >= 0) continue;  // not a handed-over crown vertex
    const Vec3& p = arch.positions[v];
    if (kept.near(p) || near_margin.any_within(p)) continue;
    double e = kRadius, f = kRadius;
    int s = -1;
    cut_grid.for_each_within(p, [&](int i, double d) {
      const int u = cm.tooth[static_cast<size_t>(i)];
      if (u != t && d < e) e = d, s = u;
    });
    new_grid.for_each_within(p, [&](int i, double d) {
      if (wm.tooth[static_cast<size_t>(i)] == t) f = std::min(f, d);
    });
    if (s < 0) continue;
    kept.insert(p);
    const double w = 0.5 + 0.5 * e / std::max(e + f, 1e-9);
    out.push_back({static_cast<int>(v), {t, s}, {w, 1.0 - w}, spacing});
  }
}

void border_anchors(const Mesh& arch, const ArchParts& parts, double gap, double spacing,
                    std::span<const char> given_flags, std::vector<BlendAnchor>& out) {
  if (!(gap > 1.0)) return;
  std::vector<char> storage;
  const std::span<const char> flags = detail::border_flags_or_computed(arch, given_flags, storage);
  std::vector<Vec3> border;
  detail::SpacedSet thin(0.2);
  for (size_t v = 0; v < flags.size(); ++v) {
    if (flags[v] == 1 && parts.vertex_tooth[v] < 0 && thin.add(arch.positions[v]))
      border.push_back(arch.positions[v]);
  }
  if (border.empty()) return;
  const detail::PointGrid border_grid(std::move(border), gap);
  const detail::MarginPoints m = thinned_margins(arch, parts);
  const detail::PointGrid margin_grid(m.position, gap);
  const detail::PointGrid near_margin(m.position, spacing);
  detail::SpacedSet kept(spacing);
  for (size_t v = 0; v < arch.positions.size(); ++v) {
    if (parts.vertex_tooth[v] >= 0 || flags[v] != 0) continue;
    const Vec3& p = arch.positions[v];
    if (kept.near(p) || !border_grid.any_within(p) || near_margin.any_within(p)) continue;
    double db = gap, dt = gap;
    int t = -1;
    border_grid.for_each_within(p, [&](int, double d) { db = std::min(db, d); });
    if (db < 1.0) continue;
    margin_grid.for_each_within(p, [&](int i, double d) {
      if (d < dt) dt = d, t = m.tooth[static_cast<size_t>(i)];
    });
    if (t < 0 || db + dt > gap) continue;
    kept.insert(p);
    out.push_back({static_cast<int>(v), {t, -1}, {db / (db + dt), 0.0}, spacing, db});
  }
}

// Gum between the margins of two neighbours (widened) closer than `gap` along a straight path: a vertex at
// distance d_T from the nearest margin (tooth T) and d_S from the nearest margin of another tooth S follows
// T by d_S / (d_T + d_S) and S by the rest, the straight fall from one margin to the other.
void interdental_anchors(const Mesh& arch, const ArchParts& parts, double gap, double spacing,
                         std::span<const char> given_flags, std::vector<BlendAnchor>& out) {
  if (!(gap > 0.0)) return;
  std::vector<char> storage;
  const std::span<const char> flags = detail::border_flags_or_computed(arch, given_flags, storage);
  const detail::MarginPoints m = thinned_margins(arch, parts);
  const detail::PointGrid margin_grid(m.position, gap);
  const detail::PointGrid near_margin(m.position, spacing);
  detail::SpacedSet kept(spacing);
  for (const BlendAnchor& a : out) kept.insert(arch.positions[static_cast<size_t>(a.vertex)]);
  for (size_t v = 0; v < arch.positions.size(); ++v) {
    if (parts.vertex_tooth[v] >= 0 || flags[v] != 0) continue;
    const Vec3& p = arch.positions[v];
    if (kept.near(p) || near_margin.any_within(p)) continue;
    double dt = gap, ds = gap;
    int t = -1, s = -1;
    margin_grid.for_each_within(p, [&](int i, double d) {
      if (d < dt) dt = d, t = m.tooth[static_cast<size_t>(i)];
    });
    if (t < 0) continue;
    margin_grid.for_each_within(p, [&](int i, double d) {
      const int u = m.tooth[static_cast<size_t>(i)];
      if (u != t && d < ds) ds = d, s = u;
    });
    if (s < 0 || dt + ds > gap) continue;
    kept.insert(p);
    out.push_back({static_cast<int>(v), {t, s}, {ds / (dt + ds), dt / (dt + ds)}, spacing});
  }
}
}  // namespace

std::vector<BlendAnchor> gum_blend_anchors(const Mesh& arch, const ArchParts& cut, const ArchParts& widened,
                                           const BlendAnchorOptions& options) {
  if (cut.vertex_tooth.size() != arch.positions.size() ||
      widened.vertex_tooth.size() != arch.positions.size() || cut.teeth.size() != widened.teeth.size()) {
    throw InvalidInput("gum blend anchors: the segmentations do not belong to this arch");
  }
  if (!(options.papilla_spacing > 0.0) || !(options.border_spacing > 0.0) ||
      !(options.interdental_spacing > 0.0)) {
    throw InvalidInput("gum blend anchors: the spacings must be > 0 mm");
  }
  std::vector<BlendAnchor> out;
  papilla_anchors(arch, cut, widened, options.papilla_spacing, out);
  border_anchors(arch, widened, options.border_gap, options.border_spacing, options.border_flags, out);
  interdental_anchors(arch, widened, options.interdental_gap, options.interdental_spacing,
                      options.border_flags, out);
  return out;
}

}  // namespace orthoset
