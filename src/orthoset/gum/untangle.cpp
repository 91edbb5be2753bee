#include "orthoset/gum/untangle.hpp"

#include <algorithm>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/teeth/solid_check.hpp"

namespace orthoset {
namespace {

std::vector<std::pair<int, int>> gum_pairs(const Mesh& arch, const ArchParts& parts) {
  std::vector<std::pair<int, int>> out;
  for (const auto& [a, b] : self_intersecting_faces(arch)) {
    if (parts.face_label[static_cast<size_t>(a)] == 0 || parts.face_label[static_cast<size_t>(b)] == 0)
      out.emplace_back(a, b);
  }
  return out;
}

}  // namespace

UntangleResult untangle_gum(Mesh& arch, const ArchParts& parts, int max_rounds) {
  if (parts.face_label.size() != arch.faces.size() || parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput("untangle gum: the segmentation does not belong to this arch");
  }
  UntangleResult r;
  auto pairs = gum_pairs(arch, parts);
  r.intersections_before = static_cast<int>(pairs.size());
  if (pairs.empty()) return r;
  const MeshTopology topo(arch);
  const std::vector<Vec3> rest = arch.positions;
  const size_t n = arch.positions.size();
  auto movable = [&](int v) {
    return parts.vertex_tooth[static_cast<size_t>(v)] < 0 && !topo.is_boundary_vertex(v);
  };
  std::vector<char> region(n, 0);
  for (int round = 0; round < max_rounds && !pairs.empty(); ++round) {
    // Grow: the gum corners of every intersecting face, plus one ring around the region.
    std::vector<char> grown = region;
    for (const auto& [a, b] : pairs) {
      for (int f : {a, b}) {
        for (int v : arch.faces[static_cast<size_t>(f)]) {
          if (movable(v)) grown[static_cast<size_t>(v)] = 1;
        }
      }
    }
    if (round > 0) {
      for (size_t v = 0; v < n; ++v) {
        if (!region[v]) continue;
        for (int w : topo.vertex_neighbors(static_cast<int>(v))) {
          if (movable(w)) grown[static_cast<size_t>(w)] = 1;
        }
      }
    }
    region = std::move(grown);
    // Five Jacobi steps of umbrella smoothing over the region.
    for (int step = 0; step < 5; ++step) {
      std::vector<Vec3> next = arch.positions;
      for (size_t v = 0; v < n; ++v) {
        if (!region[v]) continue;
        const auto nb = topo.vertex_neighbors(static_cast<int>(v));
        if (nb.empty()) continue;
        Vec3 mean = Vec3::Zero();
        for (int w : nb) mean += arch.positions[static_cast<size_t>(w)];
        next[v] = mean / static_cast<double>(nb.size());
      }
      arch.positions = std::move(next);
    }
    pairs = gum_pairs(arch, parts);
  }
  r.intersections_after = static_cast<int>(pairs.size());
  for (size_t v = 0; v < n; ++v) {
    if (!region[v]) continue;
    ++r.moved_vertices;
    r.max_displacement = std::max(r.max_displacement, (arch.positions[v] - rest[v]).norm());
  }
  return r;
}

}  // namespace orthoset
