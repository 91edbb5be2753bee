#include "orthoset/segmentation/automatic_segmentation.hpp"

#include <map>
#include <queue>

#include "orthoset/segmentation/feature_region.hpp"

namespace orthoset {
namespace {

// Multi-source Dijkstra along the edges (mm): from the vertices where `source` holds, over the edges where
// `joins` holds.
template <class Source, class Joins>
std::vector<double> edge_distance(const Mesh& mesh, const MeshTopology& topo, Source source, Joins joins) {
  const auto n = static_cast<size_t>(topo.num_vertices());
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (size_t v = 0; v < n; ++v)
    if (source(static_cast<int>(v))) dist[v] = 0, heap.emplace(0.0, static_cast<int>(v));
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[static_cast<size_t>(v)]) continue;
    for (int w : topo.vertex_neighbors(v)) {
      if (!joins(v, w)) continue;
      const double nd =
          d + (mesh.positions[static_cast<size_t>(w)] - mesh.positions[static_cast<size_t>(v)]).norm();
      if (nd < dist[static_cast<size_t>(w)]) dist[static_cast<size_t>(w)] = nd, heap.emplace(nd, w);
    }
  }
  return dist;
}

// mm from every vertex to the nearest gingiva vertex (label 0).
std::vector<double> distance_to_gingiva(const Mesh& mesh, const MeshTopology& topo,
                                        std::span<const int> labels) {
  return edge_distance(
      mesh, topo, [&](int v) { return labels[static_cast<size_t>(v)] == 0; }, [](int, int) { return true; });
}

// mm from every tooth vertex to its region's outline, inside the region.
std::vector<double> depth_in_region(const Mesh& mesh, const MeshTopology& topo, std::span<const int> labels) {
  auto label = [&](int v) { return labels[static_cast<size_t>(v)]; };
  return edge_distance(
      mesh, topo,
      [&](int v) {
        if (label(v) <= 0) return false;
        if (topo.is_boundary_vertex(v)) return true;
        for (int w : topo.vertex_neighbors(v))
          if (label(w) != label(v)) return true;
        return false;
      },
      [&](int v, int w) { return label(v) > 0 && label(w) == label(v); });
}

// The second pass's seeds (AutomaticOptions::reseed_at_centres), from the first pass's labels.
std::vector<ToothSeed> centred_seeds(const ToothSegmenter& seg, const AutoSeeds& found,
                                     const AutomaticOptions& o) {
  const Mesh& mesh = seg.mesh();
  const std::vector<int>& labels = seg.labels();
  std::map<int, size_t> tooth_of;  // FDI -> index into found.teeth
  for (size_t i = 0; i < found.teeth.size(); ++i) tooth_of[found.teeth[i].fdi] = i;
  const std::vector<double> depth = depth_in_region(mesh, seg.topology(), labels);
  std::vector<size_t> tooth(labels.size(), found.teeth.size());  // of each vertex (size(): none)
  std::vector<double> deepest(found.teeth.size(), 0);
  for (size_t v = 0; v < labels.size(); ++v) {
    const auto it = labels[v] > 0 ? tooth_of.find(labels[v]) : tooth_of.end();
    if (it == tooth_of.end()) continue;
    tooth[v] = it->second;
    deepest[it->second] = std::max(deepest[it->second], depth[v]);
  }
  std::vector<int> best(found.teeth.size(), -1);
  std::vector<double> nearest(found.teeth.size(), std::numeric_limits<double>::infinity());
  for (size_t v = 0; v < labels.size(); ++v) {
    const size_t t = tooth[v];
    if (t == found.teeth.size() || depth[v] < o.centre_depth_share * deepest[t]) continue;
    const double d = (mesh.positions[v] - found.teeth[t].crown_centroid).squaredNorm();
    if (d < nearest[t]) nearest[t] = d, best[t] = static_cast<int>(v);
  }
  const std::vector<double> to_gum = distance_to_gingiva(mesh, seg.topology(), labels);
  std::vector<ToothSeed> out;
  for (size_t t = 0; t < found.teeth.size(); ++t)
    if (best[t] >= 0)
      out.push_back({best[t], found.teeth[t].fdi,
                     o.gum_clearance >= 0
                         ? std::max(0.0, to_gum[static_cast<size_t>(best[t])] - o.gum_clearance)
                         : -1.0});
  return out;
}

}  // namespace

Jaw renumber_teeth(ToothSegmenter& seg, const ArchFrame& frame, Jaw jaw, const NumberingOptions& options) {
  const Mesh& mesh = seg.mesh();
  const std::vector<double> area = vertex_areas(mesh);
  struct Acc {
    Vec3 c = Vec3::Zero();
    double a = 0, lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  };
  std::map<int, Acc> acc;
  const auto& labels = seg.labels();
  for (size_t v = 0; v < labels.size(); ++v) {
    if (labels[v] <= 0) continue;
    Acc& t = acc[labels[v]];
    t.c += area[v] * mesh.positions[v];
    t.a += area[v];
  }
  for (auto& [id, t] : acc)
    if (t.a > 0) t.c /= t.a;
  for (size_t v = 0; v < labels.size(); ++v) {
    if (labels[v] <= 0) continue;
    Acc& t = acc[labels[v]];
    const double s = frame.arch_position(mesh.positions[v]);
    t.lo = std::min(t.lo, s), t.hi = std::max(t.hi, s);
  }
  std::vector<int> ids;
  std::vector<ToothPlace> places;
  for (const auto& [id, t] : acc) {
    ids.push_back(id);
    places.push_back({frame.arch_position(t.c), t.hi - t.lo, t.c});
  }
  const Numbering num = number_teeth(places, jaw, options);
  // Two steps so that a new number never collides with an old one.
  for (size_t i = 0; i < ids.size(); ++i) seg.renumber(ids[i], 2000 + static_cast<int>(i));
  for (size_t i = 0; i < ids.size(); ++i) seg.renumber(2000 + static_cast<int>(i), num.fdi[i]);
  return num.jaw;
}

AutomaticResult segment_automatically(ToothSegmenter& seg, const AutomaticOptions& options) {
  AutomaticResult out;
  const AutoSeeds found =
      find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature(), options.seeding, options.jaw);
  out.frame = found.frame;
  out.jaw = found.jaw;
  std::vector<ToothSeed> seeds;
  for (const auto& t : found.teeth)
    for (int v : t.seeds) seeds.push_back({v, t.fdi});
  seg.set_seeds(seeds);
  if (options.reseed_at_centres) {
    std::vector<ToothSeed> centred = centred_seeds(seg, found, options);
    if (!centred.empty()) seg.set_centred_seeds(std::move(centred));
  }
  out.teeth = static_cast<int>(found.teeth.size());
  return out;
}

}  // namespace orthoset
