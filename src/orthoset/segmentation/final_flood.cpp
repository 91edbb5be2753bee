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

}  // namespace orthoset
