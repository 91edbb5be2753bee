#include "orthoset/gum/papilla.hpp"

#include <algorithm>
#include <limits>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {

ArchParts widen_papillae(const Mesh& arch, const ArchParts& parts, double width) {
  if (parts.face_label.size() != arch.faces.size() || parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput("widen papillae: the segmentation does not belong to this arch");
  }
  if (!(width > 0.0)) return parts;
  detail::MarginPoints margin = detail::margin_points(arch, parts);
  const std::vector<int> margin_tooth = std::move(margin.tooth);
  const detail::PointGrid grid(std::move(margin.position), width);
  // Per crown vertex: distance (mm, straight line) to the nearest margin vertex of another tooth, when
  // below `width`.
  constexpr double kFar = std::numeric_limits<double>::infinity();
  std::vector<double> other(arch.positions.size(), kFar);
  for (size_t v = 0; v < arch.positions.size(); ++v) {
    const int t = parts.vertex_tooth[v];
    if (t < 0) continue;
    grid.for_each_within(arch.positions[v], [&](int i, double d) {
      if (margin_tooth[static_cast<size_t>(i)] != t) other[v] = std::min(other[v], d);
    });
  }
  // Per tooth: how far its crown is cut back. A crown narrower than about twice the width (a small incisor
  // between two neighbours) would be handed to the gum whole and dropped by the re-cut: its width is
  // narrowed by kStep until the re-cut keeps it (below kMinWidth it keeps its faces as cut). Each pass
  // narrows at least one tooth, so this ends.
  constexpr double kStep = 0.25, kMinWidth = 0.5;  // mm
  std::vector<double> tooth_width(parts.teeth.size(), width);
  for (;;) {
    std::vector<int> labels = parts.face_label;
    for (size_t f = 0; f < labels.size(); ++f) {
      if (labels[f] == 0) continue;
      for (int v : arch.faces[f]) {
        const int t = parts.vertex_tooth[static_cast<size_t>(v)];
        if (t >= 0 && other[static_cast<size_t>(v)] < tooth_width[static_cast<size_t>(t)]) labels[f] = 0;
      }
    }
    ArchParts out = extract_parts_from_face_labels(arch, labels);
    bool lost = false;
    for (size_t t = 0; t < parts.teeth.size(); ++t) {
      const int fdi = parts.teeth[t].fdi;
      if (std::any_of(out.teeth.begin(), out.teeth.end(), [&](const ToothPart& o) { return o.fdi == fdi; }))
        continue;
      lost = true;
      tooth_width[t] = tooth_width[t] - kStep >= kMinWidth ? tooth_width[t] - kStep : 0.0;
    }
    if (!lost) return out;
  }
}

}  // namespace orthoset
