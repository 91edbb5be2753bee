#include "orthoset/gum/untangle.hpp"

#include <algorithm>
#include <cmath>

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

// Gum edges folded back onto themselves: the normals of their two gum faces more than kFoldDeg apart (a
// crease of the scanner's reconstruction, two faces nearly closed like a book). Such a fold touches itself
// under the smallest deformation, so it is relaxed like an intersection.
constexpr double kFoldDeg = 150.0;
// Only folds with a corner that may move are returned.
template <class Movable>
std::vector<std::pair<int, int>> gum_folds(const Mesh& arch, const ArchParts& parts, const MeshTopology& topo,
                                           const Movable& movable) {
  std::vector<std::pair<int, int>> out;
  const double limit = std::cos(kFoldDeg * M_PI / 180.0);
  auto normal = [&](int f) {
    const Face& c = arch.faces[static_cast<size_t>(f)];
    const auto& p = arch.positions;
    return (p[static_cast<size_t>(c[1])] - p[static_cast<size_t>(c[0])])
        .cross(p[static_cast<size_t>(c[2])] - p[static_cast<size_t>(c[0])])
        .normalized();
  };
  for (int e = 0; e < topo.num_edges(); ++e) {
    const auto ef = topo.edge_faces(e);
    if (ef.size() != 2 || parts.face_label[static_cast<size_t>(ef[0])] != 0 ||
        parts.face_label[static_cast<size_t>(ef[1])] != 0)
      continue;
    if (!(normal(ef[0]).dot(normal(ef[1])) < limit)) continue;
    bool free = false;
    for (int f : {ef[0], ef[1]}) {
      for (int v : arch.faces[static_cast<size_t>(f)]) free = free || movable(v);
    }
    if (free) out.emplace_back(ef[0], ef[1]);
  }
  return out;
}

}  // namespace

UntangleResult untangle_gum(Mesh& arch, const ArchParts& parts, int max_rounds) {
  if (parts.face_label.size() != arch.faces.size() || parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput("untangle gum: the segmentation does not belong to this arch");
  }
  UntangleResult r;
  const MeshTopology topo(arch);
  auto movable = [&](int v) {
    return parts.vertex_tooth[static_cast<size_t>(v)] < 0 && !topo.is_boundary_vertex(v);
  };
  auto pairs = gum_pairs(arch, parts);
  r.intersections_before = static_cast<int>(pairs.size());
  const auto folds = gum_folds(arch, parts, topo, movable);
  r.folds_before = static_cast<int>(folds.size());
  pairs.insert(pairs.end(), folds.begin(), folds.end());
  if (pairs.empty()) return r;
  const std::vector<Vec3> rest = arch.positions;
  const size_t n = arch.positions.size();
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
    r.intersections_after = static_cast<int>(pairs.size());
    const auto left = gum_folds(arch, parts, topo, movable);
    r.folds_after = static_cast<int>(left.size());
    pairs.insert(pairs.end(), left.begin(), left.end());
  }
  for (size_t v = 0; v < n; ++v) {
    if (!region[v]) continue;
    ++r.moved_vertices;
    r.max_displacement = std::max(r.max_displacement, (arch.positions[v] - rest[v]).norm());
  }
  return r;
}

}  // namespace orthoset
