#include "orthoset/segmentation/final_flood.hpp"

#include <vector>

namespace orthoset {

std::map<int, double> gum_outline_groove_shares(const MeshTopology& topo, std::span<const int> labels,
                                                std::span<const char> feature) {
  std::map<int, std::pair<int, int>> count;  // FDI -> (gum outline vertices, of which on or by a groove)
  for (size_t v = 0; v < labels.size(); ++v) {
    if (labels[v] <= 0) continue;
    const int vi = static_cast<int>(v);
    bool outline = false, groove = feature[v] != 0;
    for (int w : topo.vertex_neighbors(vi)) {
      outline = outline || labels[static_cast<size_t>(w)] == 0;
      groove = groove || feature[static_cast<size_t>(w)] != 0;
    }
    if (!outline) continue;
    auto& c = count[labels[v]];
    ++c.first;
    if (groove) ++c.second;
  }
  std::map<int, double> share;
  for (const auto& [fdi, c] : count) share[fdi] = static_cast<double>(c.second) / c.first;
  return share;
}

std::vector<int> teeth_off_their_grooves(const MeshTopology& topo, std::span<const int> before,
                                         std::span<const int> after, std::span<const char> feature,
                                         double min_share) {
  const std::map<int, double> was = gum_outline_groove_shares(topo, before, feature);
  std::vector<int> off;
  for (const auto& [fdi, share] : gum_outline_groove_shares(topo, after, feature)) {
    const auto it = was.find(fdi);
    if (share < min_share && share < (it == was.end() ? 1.0 : it->second)) off.push_back(fdi);
  }
  return off;
}

ShrunkTeeth teeth_shrunk_by_a_flood(std::span<const int> before, std::span<const int> after,
                                    double min_share) {
  struct Count {
    int before = 0, kept = 0, to_gum = 0;
  };
  std::map<int, Count> count;
  for (size_t v = 0; v < before.size() && v < after.size(); ++v) {
    if (before[v] <= 0) continue;
    Count& c = count[before[v]];
    ++c.before;
    if (after[v] == before[v]) ++c.kept;
    if (after[v] <= 0) ++c.to_gum;
  }
  ShrunkTeeth out;
  for (const auto& [fdi, c] : count) {
    if (c.kept >= min_share * c.before) continue;
    (2 * c.to_gum > c.before - c.kept ? out.to_gum : out.to_teeth).push_back(fdi);
  }
  return out;
}

}  // namespace orthoset
