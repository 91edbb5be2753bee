#include "orthoset/gum/papilla.hpp"

#include <algorithm>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {

ArchParts widen_papillae(const Mesh& arch, const ArchParts& parts, double width) {
  if (parts.face_label.size() != arch.faces.size() || parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput("widen papillae: the segmentation does not belong to this arch");
  }
  if (!(width > 0.0)) return parts;
  std::vector<Vec3> margin_pos;
  std::vector<int> margin_tooth;
  for (size_t t = 0; t < parts.teeth.size(); ++t) {
    for (int v : parts.teeth[t].margin) {
      margin_pos.push_back(arch.positions[static_cast<size_t>(v)]);
      margin_tooth.push_back(static_cast<int>(t));
    }
  }
  const detail::PointGrid grid(std::move(margin_pos), width);
  // Per vertex: does it lie within `width` of another tooth's margin?
  std::vector<char> near(arch.positions.size(), 0);
  for (size_t v = 0; v < arch.positions.size(); ++v) {
    const int t = parts.vertex_tooth[v];
    if (t < 0) continue;
    grid.for_each_within(arch.positions[v], [&](int i, double) {
      if (margin_tooth[static_cast<size_t>(i)] != t) near[v] = 1;
    });
  }
  std::vector<int> labels = parts.face_label;
  for (size_t f = 0; f < labels.size(); ++f) {
    if (labels[f] == 0) continue;
    for (int v : arch.faces[f]) {
      if (near[static_cast<size_t>(v)]) labels[f] = 0;
    }
  }
  // A crown narrower than twice the width (a small incisor between two neighbours) would be handed to the
  // gum whole and dropped by the re-cut: such teeth keep their faces as cut (not widened). Each pass
  // restores at least one tooth, so this ends.
  for (;;) {
    ArchParts out = extract_parts_from_face_labels(arch, labels);
    std::vector<int> lost;
    for (const ToothPart& tooth : parts.teeth) {
      bool kept = false;
      for (const ToothPart& t : out.teeth) kept = kept || t.fdi == tooth.fdi;
      if (!kept) lost.push_back(tooth.fdi);
    }
    if (lost.empty()) return out;
    for (size_t f = 0; f < labels.size(); ++f) {
      const int l = parts.face_label[f];
      if (l != 0 && std::find(lost.begin(), lost.end(), l) != lost.end()) labels[f] = l;
    }
  }
}

}  // namespace orthoset
