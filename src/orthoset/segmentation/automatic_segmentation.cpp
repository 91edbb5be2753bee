#include "orthoset/segmentation/automatic_segmentation.hpp"

#include <map>

#include "orthoset/segmentation/feature_region.hpp"

namespace orthoset {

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
  out.teeth = static_cast<int>(found.teeth.size());
  return out;
}

}  // namespace orthoset
