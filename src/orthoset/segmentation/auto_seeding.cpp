#include "orthoset/segmentation/auto_seeding.hpp"

#include <algorithm>
#include <cmath>

#include "orthoset/segmentation/feature_region.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"

namespace orthoset {
namespace {

void describe(const Mesh& mesh, const std::vector<double>& area, const ArchFrame& fr, ToothCandidate& t) {
  t.centroid = Vec3::Zero();
  t.area = 0;
  for (int v : t.vertices) {
    t.centroid += area[static_cast<size_t>(v)] * mesh.positions[static_cast<size_t>(v)];
    t.area += area[static_cast<size_t>(v)];
  }
  if (t.area > 0) t.centroid /= t.area;
  t.arch_position = fr.arch_position(t.centroid);
  t.arch_min = std::numeric_limits<double>::infinity();
  t.arch_max = -t.arch_min;
  for (int v : t.vertices) {
    const double s = fr.arch_position(mesh.positions[static_cast<size_t>(v)]);
    t.arch_min = std::min(t.arch_min, s);
    t.arch_max = std::max(t.arch_max, s);
  }
}

/// The widest a single crown is expected to be (mm of arch length) at arch position s (mm from the midline).
double expected_max_width(double s, const AutoSeedOptions& o) {
  const double a = std::abs(s);
  return a < 20 ? o.anterior_max_width : (a < 34 ? o.premolar_max_width : o.max_tooth_width);
}

}  // namespace

AutoSeeds find_tooth_seeds(const Mesh& mesh, const MeshTopology& topo, const Curvature& curvature,
                           const AutoSeedOptions& options) {
  AutoSeeds out;
  out.frame = find_arch_frame(mesh, topo, curvature);
  const ArchFrame& fr = out.frame;
  const int n = mesh.num_vertices();
  const std::vector<double> area = vertex_areas(mesh);
  std::vector<char> feature(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v)
    feature[static_cast<size_t>(v)] = curvature.k_min[static_cast<size_t>(v)] < -options.candidate_threshold;
  remove_small_components(mesh, topo, feature, 1, 1.0);
  std::vector<double> h(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v)
    h[static_cast<size_t>(v)] = fr.local(mesh.positions[static_cast<size_t>(v)]).z();
  // Crown level along the arch: the highest surface in each 3 mm of arch length (the occlusal plane of a
  // tilted scan or a curve of Spee is not flat, so one global level would lose the lower teeth).
  std::vector<double> arch_s(static_cast<size_t>(n));
  double smin = std::numeric_limits<double>::infinity(), smax = -smin;
  for (int v = 0; v < n; ++v) {
    arch_s[static_cast<size_t>(v)] = fr.arch_position(mesh.positions[static_cast<size_t>(v)]);
    smin = std::min(smin, arch_s[static_cast<size_t>(v)]);
    smax = std::max(smax, arch_s[static_cast<size_t>(v)]);
  }
  const double bin = 3.0;
  const int nbins = std::max(1, static_cast<int>((smax - smin) / bin) + 1);
  std::vector<double> bin_top(static_cast<size_t>(nbins), -std::numeric_limits<double>::infinity());
  auto bin_of = [&](int v) {
    return std::clamp(static_cast<int>((arch_s[static_cast<size_t>(v)] - smin) / bin), 0, nbins - 1);
  };
  for (int v = 0; v < n; ++v) {
    auto& t = bin_top[static_cast<size_t>(bin_of(v))];
    t = std::max(t, h[static_cast<size_t>(v)]);
  }
  std::vector<double> level(static_cast<size_t>(nbins));
  for (int b = 0; b < nbins; ++b) {
    double m = bin_top[static_cast<size_t>(b)];
    for (int d = -1; d <= 1; ++d)
      if (b + d >= 0 && b + d < nbins) m = std::max(m, bin_top[static_cast<size_t>(b + d)]);
    level[static_cast<size_t>(b)] = m;
  }
  auto crown_level = [&](int v) { return level[static_cast<size_t>(bin_of(v))]; };
  // Pieces of the non-feature surface.
  std::vector<int> comp(static_cast<size_t>(n), -1);
  std::vector<ToothCandidate> pieces;
  std::vector<int> border_count;
  std::vector<double> top;
  std::vector<int> stack;
  for (int s = 0; s < n; ++s) {
    if (feature[static_cast<size_t>(s)] || comp[static_cast<size_t>(s)] >= 0) continue;
    ToothCandidate t;
    int nb = 0;
    double hmax = -std::numeric_limits<double>::infinity();  // height above the local crown level
    const int id = static_cast<int>(pieces.size());
    stack.assign(1, s);
    comp[static_cast<size_t>(s)] = id;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      t.vertices.push_back(v);
      nb += topo.is_boundary_vertex(v);
      hmax = std::max(hmax, h[static_cast<size_t>(v)] - crown_level(v));
      for (int w : topo.vertex_neighbors(v))
        if (!feature[static_cast<size_t>(w)] && comp[static_cast<size_t>(w)] < 0) {
          comp[static_cast<size_t>(w)] = id;
          stack.push_back(w);
        }
    }
    pieces.push_back(std::move(t));
    border_count.push_back(nb);
    top.push_back(hmax);
  }
  size_t gum = 0;
  for (size_t i = 0; i < pieces.size(); ++i)
    if (pieces[i].vertices.size() > pieces[gum].vertices.size()) gum = i;
  // Crowns swallowed by the gingiva piece (weak grooves, often incisors): its parts near the crown level.
  {
    std::vector<char> high(static_cast<size_t>(n), 0);
    for (int v : pieces[gum].vertices)
      high[static_cast<size_t>(v)] = h[static_cast<size_t>(v)] > crown_level(v) - options.gum_cut_depth;
    std::vector<char> seen(static_cast<size_t>(n), 0);
    std::vector<ToothCandidate> extra;
    for (int s0 : pieces[gum].vertices) {
      if (!high[static_cast<size_t>(s0)] || seen[static_cast<size_t>(s0)]) continue;
      ToothCandidate t;
      stack.assign(1, s0);
      seen[static_cast<size_t>(s0)] = 1;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        t.vertices.push_back(v);
        for (int w : topo.vertex_neighbors(v))
          if (high[static_cast<size_t>(w)] && !seen[static_cast<size_t>(w)]) {
            seen[static_cast<size_t>(w)] = 1;
            stack.push_back(w);
          }
      }
      extra.push_back(std::move(t));
    }
    for (auto& t : extra) {
      pieces.push_back(std::move(t));
      border_count.push_back(0);
      top.push_back(0.0);
    }
  }
  std::vector<ToothCandidate> teeth;
  for (size_t i = 0; i < pieces.size(); ++i) {
    if (i == gum || border_count[i] > 10 || top[i] < -options.max_depth) continue;
    describe(mesh, area, fr, pieces[i]);
    if (pieces[i].area < options.min_tooth_area) continue;
    teeth.push_back(std::move(pieces[i]));
  }
  std::sort(teeth.begin(), teeth.end(), [](const ToothCandidate& a, const ToothCandidate& b) {
    return a.arch_position < b.arch_position;
  });
  // Split pieces wider than a tooth along the arch.
  std::vector<ToothCandidate> split;
  for (auto& t : teeth) {
    const double width = t.arch_max - t.arch_min;
    const bool front = std::abs(t.arch_position) < options.anterior_extent;
    const double limit = front ? options.anterior_split_width : options.max_tooth_width;
    const int k = width > limit ? std::max(2, static_cast<int>(std::round(width / (front ? 7.0 : 9.0)))) : 1;
    if (k <= 1) {
      split.push_back(std::move(t));
      continue;
    }
    std::vector<ToothCandidate> parts(static_cast<size_t>(k));
    for (int v : t.vertices) {
      const double s = (fr.arch_position(mesh.positions[static_cast<size_t>(v)]) - t.arch_min) / width;
      parts[static_cast<size_t>(std::clamp(static_cast<int>(s * k), 0, k - 1))].vertices.push_back(v);
    }
    for (auto& p : parts)
      if (!p.vertices.empty()) {
        describe(mesh, area, fr, p);
        split.push_back(std::move(p));
      }
  }
  // Pieces of one crown (cusps cut apart by fissures) overlap along the arch or together stay narrower
  // than a tooth: merge the narrowest such neighbour pair first.
  std::sort(split.begin(), split.end(), [](const ToothCandidate& a, const ToothCandidate& b) {
    return a.arch_position < b.arch_position;
  });
  while (split.size() > 1) {
    double best = std::numeric_limits<double>::infinity();
    size_t bi = 0, bj = 0;
    for (size_t i = 0; i < split.size(); ++i)
      for (size_t j = i + 1; j < split.size() && j <= i + 3; ++j) {
        const auto& a = split[i];
        const auto& b = split[j];
        const double lo = std::min(a.arch_min, b.arch_min), hi = std::max(a.arch_max, b.arch_max);
        const double overlap = std::min(a.arch_max, b.arch_max) - std::max(a.arch_min, b.arch_min);
        const double smaller = std::min(a.arch_max - a.arch_min, b.arch_max - b.arch_min);
        const double cap = expected_max_width(0.5 * (a.arch_position + b.arch_position), options);
        const bool same = overlap > 0.6 * smaller || hi - lo <= cap;
        if (same && hi - lo < best && std::abs(a.arch_position - b.arch_position) < cap)
          best = hi - lo, bi = i, bj = j;
      }
    if (!std::isfinite(best)) break;
    split[bi].vertices.insert(split[bi].vertices.end(), split[bj].vertices.begin(), split[bj].vertices.end());
    describe(mesh, area, fr, split[bi]);
    split.erase(split.begin() + static_cast<long>(bj));
    std::sort(split.begin(), split.end(), [](const ToothCandidate& a, const ToothCandidate& b) {
      return a.arch_position < b.arch_position;
    });
  }
  std::sort(split.begin(), split.end(), [](const ToothCandidate& a, const ToothCandidate& b) {
    return a.arch_position < b.arch_position;
  });
  // Seeds: most central vertex of each candidate.
  std::vector<int> lab(static_cast<size_t>(n), 0);
  for (size_t i = 0; i < split.size(); ++i)
    for (int v : split[i].vertices) lab[static_cast<size_t>(v)] = static_cast<int>(i) + 1;
  for (const auto& s : central_vertices(mesh, topo, lab))
    split[static_cast<size_t>(s.label - 1)].seed = s.vertex;
  // Gingiva pieces (palate, vestibule) lie off the arch and are flatter than crowns.
  std::erase_if(split, [&](const ToothCandidate& t) {
    if (t.area < options.min_tooth_area) return true;
    double kmax = 0;
    for (int v : t.vertices) kmax += curvature.k_max[static_cast<size_t>(v)];
    kmax /= static_cast<double>(t.vertices.size());
    const Vec3 l = fr.local(t.centroid);
    const double off = std::abs(l.y() + fr.curvature * l.x() * l.x());
    return off > options.max_arch_offset || (off > options.flat_arch_offset && kmax < options.min_crown_kmax);
  });
  out.teeth = std::move(split);
  return out;
}

}  // namespace orthoset
