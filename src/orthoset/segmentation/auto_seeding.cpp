#include "orthoset/segmentation/auto_seeding.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <queue>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <Eigen/Dense>

#include "orthoset/segmentation/feature_region.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"

namespace orthoset {
namespace {

void describe(const Mesh& mesh, const std::vector<double>& area, const std::vector<double>& arch_s,
              ToothCandidate& t) {
  t.centroid = Vec3::Zero();
  t.area = 0;
  t.arch_position = 0;
  t.arch_min = std::numeric_limits<double>::infinity();
  t.arch_max = -t.arch_min;
  for (int v : t.vertices) {
    const double a = area[static_cast<size_t>(v)], s = arch_s[static_cast<size_t>(v)];
    t.centroid += a * mesh.positions[static_cast<size_t>(v)];
    t.area += a;
    t.arch_position += a * s;
    t.arch_min = std::min(t.arch_min, s);
    t.arch_max = std::max(t.arch_max, s);
  }
  if (t.area > 0) t.centroid /= t.area, t.arch_position /= t.area;
}

/// The area (mm²) each of `parts` (disjoint subsets of `piece`) would have grown back over the rest of
/// `piece`: each vertex of the piece counted for the part nearest to it along the piece's edges
/// (multi-source Dijkstra inside the piece). `owner` is per-vertex scratch (-1 on entry and on return).
std::vector<double> regrown_areas(const Mesh& mesh, const MeshTopology& topo, const std::vector<double>& area,
                                  const std::vector<int>& piece, const std::vector<ToothCandidate>& parts,
                                  std::vector<int>& owner, std::vector<double>& dist) {
  constexpr int kOutside = -1, kFree = -2;
  for (int v : piece) owner[static_cast<size_t>(v)] = kFree;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (size_t u = 0; u < parts.size(); ++u)
    for (int v : parts[u].vertices) {
      owner[static_cast<size_t>(v)] = static_cast<int>(u);
      dist[static_cast<size_t>(v)] = 0;
      heap.push({0.0, v});
    }
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[static_cast<size_t>(v)]) continue;
    for (int w : topo.vertex_neighbors(v)) {
      const int ow = owner[static_cast<size_t>(w)];
      if (ow == kOutside) continue;
      const double nd =
          d + (mesh.positions[static_cast<size_t>(v)] - mesh.positions[static_cast<size_t>(w)]).norm();
      if (ow == kFree || nd < dist[static_cast<size_t>(w)]) {
        dist[static_cast<size_t>(w)] = nd;
        owner[static_cast<size_t>(w)] = owner[static_cast<size_t>(v)];
        heap.push({nd, w});
      }
    }
  }
  std::vector<double> out(parts.size(), 0.0);
  for (int v : piece) {
    const int o = owner[static_cast<size_t>(v)];
    if (o >= 0) out[static_cast<size_t>(o)] += area[static_cast<size_t>(v)];
    owner[static_cast<size_t>(v)] = kOutside;
  }
  return out;
}

/// The bend of the arch's occlusal outline: the highest surface within `band` mm of the crown curve per
/// 3 mm of arch, fitted by h = a + b s + c |s| + d s² (s = arch position, mm; b takes up a sideways tilt of
/// the frame, c a tilt to the front); returns d (1/mm), 0 with fewer than 8 bins. At most ~20000 vertices
/// are visited (evenly strided): the tops do not need every vertex.
double occlusal_bend(const Mesh& mesh, const CrownCurve& curve, const std::vector<double>& h, double band) {
  const size_t n = mesh.positions.size();
  const size_t stride = std::max<size_t>(1, n / 20000);
  std::vector<std::pair<int, std::pair<double, double>>> tops;  // bin, (height, s)
  for (size_t v = 0; v < n; v += stride) {
    const auto [s, off] = curve.locate(mesh.positions[v]);
    if (std::abs(off) > band) continue;
    tops.push_back({static_cast<int>(std::floor(s / 3.0)), {h[v], s}});
  }
  std::sort(tops.begin(), tops.end());
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d r = Eigen::Vector4d::Zero();
  int bins = 0;
  for (size_t i = 0; i < tops.size();) {
    size_t j = i;
    while (j < tops.size() && tops[j].first == tops[i].first) ++j;
    const auto& top = tops[j - 1].second;  // highest of the bin
    const Eigen::Vector4d b(1.0, top.second, std::abs(top.second), top.second * top.second);
    A += b * b.transpose();
    r += b * top.first;
    ++bins;
    i = j;
  }
  if (bins < 8) return 0.0;
  const Eigen::Vector4d q = A.colPivHouseholderQr().solve(r);
  return q.allFinite() ? q[3] : 0.0;
}

/// For every pair of pieces within reach of each other the highest pass between them (PiecePass): a
/// widest-path search from each piece over the vertices of no piece (the concave band and the rest),
/// each vertex worth `rel` (its height relative to the crown level), stopping below `-max_depth` and
/// beyond `radius` mm of the start piece's vertices' centroid.
std::vector<PiecePass> piece_passes(const Mesh& mesh, const MeshTopology& topo,
                                    const std::vector<std::vector<int>>& pieces,
                                    const std::vector<double>& rel, double max_depth, double radius) {
  const size_t n = mesh.positions.size();
  std::vector<int> owner(n, -1);
  for (size_t i = 0; i < pieces.size(); ++i)
    for (int v : pieces[i]) owner[static_cast<size_t>(v)] = static_cast<int>(i);
  // The searches from the pieces are independent of each other: they run in parallel, each thread with
  // its own work arrays (a search reads only what it stamped with its piece's tag), and their passes are
  // joined in the order of the pieces.
  struct Scratch {
    std::vector<double> best, reach;
    std::vector<int> stamp;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([&] {
    return Scratch{std::vector<double>(n, -std::numeric_limits<double>::infinity()),
                   std::vector<double>(pieces.size()), std::vector<int>(n, -1)};
  });
  std::vector<std::vector<PiecePass>> passes(pieces.size());
  using Entry = std::pair<double, int>;
  auto search = [&](size_t a, Scratch& sc) {
    std::vector<double>& best = sc.best;
    std::vector<double>& reach = sc.reach;
    std::vector<int>& stamp = sc.stamp;
    Vec3 c = Vec3::Zero();
    for (int v : pieces[a]) c += mesh.positions[static_cast<size_t>(v)];
    c /= static_cast<double>(std::max<size_t>(1, pieces[a].size()));
    std::fill(reach.begin(), reach.end(), -std::numeric_limits<double>::infinity());
    std::priority_queue<Entry> queue;
    const int tag = static_cast<int>(a);
    for (int v : pieces[a]) {
      stamp[static_cast<size_t>(v)] = tag,
      best[static_cast<size_t>(v)] = std::numeric_limits<double>::infinity();
      queue.push({std::numeric_limits<double>::infinity(), v});
    }
    while (!queue.empty()) {
      const auto [val, v] = queue.top();
      queue.pop();
      if (val < best[static_cast<size_t>(v)]) continue;
      for (int w : topo.vertex_neighbors(v)) {
        const size_t wi = static_cast<size_t>(w);
        const int o = owner[wi];
        if (o == tag) continue;
        const double nv = std::min(val, rel[wi]);
        if (o >= 0) {  // another piece: the pass ends here
          reach[static_cast<size_t>(o)] = std::max(reach[static_cast<size_t>(o)], nv);
          continue;
        }
        if (nv < -max_depth || (mesh.positions[wi] - c).norm() > radius) continue;
        if (stamp[wi] == tag && best[wi] >= nv) continue;
        stamp[wi] = tag, best[wi] = nv;
        queue.push({nv, w});
      }
    }
    for (size_t b = a + 1; b < pieces.size(); ++b)
      if (std::isfinite(reach[b])) passes[a].push_back({static_cast<int>(a), static_cast<int>(b), reach[b]});
  };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pieces.size()), [&](const tbb::blocked_range<size_t>& r) {
    Scratch& sc = scratch.local();
    for (size_t a = r.begin(); a < r.end(); ++a) search(a, sc);
  });
  std::vector<PiecePass> out;
  for (const auto& p : passes) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// The teeth of a partition of the crown pieces (their vertices `pieces`, arch positions `arch_s`, heights
// `rel` relative to the crown level).
std::vector<ToothCandidate> partition_teeth(const Mesh& mesh, const MeshTopology& topo,
                                            const AutoSeedOptions& options, const ArchPartition& part,
                                            const std::vector<std::vector<int>>& pieces,
                                            const std::vector<double>& arch_s,
                                            const std::vector<double>& area, const std::vector<double>& rel,
                                            const std::vector<double>& k_max) {
  // Each part of a piece in a tooth gets a seed at its most central vertex (several seeds with one number
  // grow into one tooth).
  std::vector<int> lab(mesh.positions.size(), 0);
  struct PartRef {
    size_t tooth;
    double area, top;
    Vec3 sum;     // area-weighted sum of its positions
    double kmax;  // area-weighted sum of its k_max
    int vertex = -1;
  };
  std::vector<PartRef> refs;
  std::vector<ToothCandidate> split;
  for (size_t ti = 0; ti < part.teeth.size(); ++ti) {
    const PartitionTooth& pt = part.teeth[ti];
    ToothCandidate t;
    t.fdi = pt.fdi;
    for (const PiecePart& pp : pt.parts) {
      const int id = static_cast<int>(refs.size()) + 1;
      double a = 0, tp = -std::numeric_limits<double>::infinity(), kmax = 0;
      Vec3 sum = Vec3::Zero();
      for (int v : pieces[static_cast<size_t>(pp.piece)]) {
        const auto u = static_cast<size_t>(v);
        const double s = arch_s[u];
        if (s < pp.s_lo || s >= pp.s_hi) continue;
        lab[u] = id;
        t.vertices.push_back(v);
        a += area[u];
        sum += area[u] * mesh.positions[u];
        kmax += area[u] * k_max[u];
        tp = std::max(tp, rel[u]);
      }
      refs.push_back({split.size(), a, tp, sum, kmax});
    }
    describe(mesh, area, arch_s, t);
    split.push_back(std::move(t));
  }
  for (const auto& s : central_vertices(mesh, topo, lab))
    refs[static_cast<size_t>(s.label - 1)].vertex = s.vertex;
  // A tooth's largest part that reaches up near the tooth's top always gets a seed; its other parts when
  // they are not specks and reach up as far, or nearly as far and are convex like cusps (a low part is
  // more likely a papilla or a gingival fold than a cusp).
  std::vector<double> tooth_top(split.size(), -std::numeric_limits<double>::infinity());
  for (const PartRef& r : refs)
    if (r.vertex >= 0) tooth_top[r.tooth] = std::max(tooth_top[r.tooth], r.top);
  auto high = [&](const PartRef& r) {
    const double depth = tooth_top[r.tooth] - r.top;
    return depth < options.seed_top_depth ||
           (depth < options.seed_cusp_depth && r.kmax >= options.seed_cusp_kmax * r.area);
  };
  for (const PartRef& r : refs) {
    ToothCandidate& t = split[r.tooth];
    if (r.vertex >= 0 && high(r) && r.area > t.seed_area) t.seed = r.vertex, t.seed_area = r.area;
  }
  std::vector<double> crown_area(split.size(), 0);
  for (const PartRef& r : refs) {
    ToothCandidate& t = split[r.tooth];
    if (r.vertex < 0) continue;
    if (r.vertex == t.seed || (r.area >= options.min_seed_area && high(r))) {
      t.seeds.push_back(r.vertex);
      if (crown_area[r.tooth] == 0) t.crown_centroid = Vec3::Zero();
      t.crown_centroid += r.sum;
      crown_area[r.tooth] += r.area;
    }
  }
  for (size_t i = 0; i < split.size(); ++i)
    if (crown_area[i] > 0) split[i].crown_centroid /= crown_area[i];
  std::erase_if(split, [](const ToothCandidate& t) { return t.seeds.empty(); });
  return split;
}

}  // namespace

AutoSeeds find_tooth_seeds(const Mesh& mesh, const MeshTopology& topo, const Curvature& curvature,
                           const AutoSeedOptions& options, Jaw jaw) {
  AutoSeeds out;
  const int n = mesh.num_vertices();
  // The arch frame and the candidate feature (cleaned of specks) do not depend on each other: computed
  // side by side.
  std::vector<double> area;
  std::vector<char> feature(static_cast<size_t>(n));
  tbb::parallel_invoke([&] { out.frame = find_arch_frame(mesh, topo, curvature); },
                       [&] {
                         area = vertex_areas(mesh);
                         for (int v = 0; v < n; ++v)
                           feature[static_cast<size_t>(v)] =
                               curvature.k_min[static_cast<size_t>(v)] < -options.candidate_threshold;
                         remove_small_components(area, topo, feature, 1, 1.0);
                       });
  const ArchFrame& fr = out.frame;
  std::vector<double> h(static_cast<size_t>(n));
  // Crown level along the arch: the highest surface in each 3 mm of arch length (the occlusal plane of a
  // tilted scan or a curve of Spee is not flat, so one global level would lose the lower teeth).
  std::vector<double> arch_s(static_cast<size_t>(n));
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 4096), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) {  // per vertex, independent
      h[static_cast<size_t>(v)] = fr.local(mesh.positions[static_cast<size_t>(v)]).z();
      arch_s[static_cast<size_t>(v)] = fr.arch_position(mesh.positions[static_cast<size_t>(v)]);
    }
  });
  double smin = std::numeric_limits<double>::infinity(), smax = -smin;
  for (int v = 0; v < n; ++v) {
    smin = std::min(smin, arch_s[static_cast<size_t>(v)]);
    smax = std::max(smax, arch_s[static_cast<size_t>(v)]);
  }
  // Bins over at most 200 mm either side (positions beyond fall into the end bins).
  smin = std::max(smin, -200.0), smax = std::min(smax, 200.0);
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
  // Each vertex's crown level, taken now: arch_s is overwritten below with positions along the crown curve
  // (another origin and scale), which these bins do not follow (read through them, the parts' tops and the
  // passes between pieces were measured against the crown level at another place along the arch).
  std::vector<double> vertex_level(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) vertex_level[static_cast<size_t>(v)] = level[static_cast<size_t>(bin_of(v))];
  auto crown_level = [&](int v) { return vertex_level[static_cast<size_t>(v)]; };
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
  // Crowns swallowed by a gingiva piece (weak grooves, often incisors): the parts near the crown level of
  // the largest piece and of every piece along the scan's border (the gingiva often falls into a buccal
  // and a lingual piece, and crowns flood into either).
  {
    const size_t npieces = pieces.size();
    std::vector<char> high(static_cast<size_t>(n), 0);
    std::vector<int> gum_vertices;
    for (size_t i = 0; i < npieces; ++i) {
      if (i != gum && !(options.cut_border_pieces && border_count[i] > options.max_border_vertices)) continue;
      gum_vertices.insert(gum_vertices.end(), pieces[i].vertices.begin(), pieces[i].vertices.end());
    }
    for (int v : gum_vertices)
      high[static_cast<size_t>(v)] = h[static_cast<size_t>(v)] > crown_level(v) - options.gum_cut_depth;
    std::vector<char> seen(static_cast<size_t>(n), 0);
    std::vector<ToothCandidate> extra;
    for (int s0 : gum_vertices) {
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
  // Candidate pieces: off the gingiva, near the crown level, not along the scan's border, and on the arch
  // (the palate and the vestibule lie off it and are flatter than crowns).
  std::vector<ToothCandidate> cand;
  for (size_t i = 0; i < pieces.size(); ++i) {
    if (i == gum || border_count[i] > options.max_border_vertices || top[i] < -options.max_depth) continue;
    describe(mesh, area, arch_s, pieces[i]);
    if (pieces[i].area < options.min_piece_area) continue;
    double kmax = 0;
    for (int v : pieces[i].vertices) kmax += curvature.k_max[static_cast<size_t>(v)];
    kmax /= static_cast<double>(pieces[i].vertices.size());
    const Vec3 l = fr.local(pieces[i].centroid);
    const double off = std::abs(l.y() + fr.curvature * l.x() * l.x());
    if (off > options.max_arch_offset || (off > options.flat_arch_offset && kmax < options.min_crown_kmax))
      continue;
    cand.push_back(std::move(pieces[i]));
  }
  std::vector<double> cand_room;  // mm²: the surface each candidate stands for (subdivide_room)
  // Pieces wider than a tooth hold several crowns joined by weak grooves: cut them again along weaker
  // concavity, then below their tops (the embrasures between crowns dip), keeping the parts that are
  // large enough; the partition groups parts of one crown back together.
  {
    std::vector<char> in(static_cast<size_t>(n), 0), seen(static_cast<size_t>(n), 0);
    std::vector<int> owner(static_cast<size_t>(n), -1);
    std::vector<double> dist(static_cast<size_t>(n), 0.0);
    const std::vector<double> levels = options.subdivide_concavity;
    const std::vector<double> depths = options.subdivide_depth;
    const size_t nlev = levels.size() + depths.size();
    auto keep = [&](int v, size_t lev) {
      if (lev < levels.size()) return curvature.k_min[static_cast<size_t>(v)] >= -levels[lev];
      return h[static_cast<size_t>(v)] > crown_level(v) - depths[lev - levels.size()];
    };
    std::vector<std::tuple<ToothCandidate, size_t, double>> work;
    for (auto& t : cand) {
      const double a = t.area;
      work.emplace_back(std::move(t), 0, a);
    }
    cand.clear();
    while (!work.empty()) {
      auto [t, lev, room] = std::move(work.back());
      work.pop_back();
      if (t.arch_max - t.arch_min <= options.subdivide_width || lev >= nlev) {
        cand.push_back(std::move(t));
        cand_room.push_back(room);
        continue;
      }
      for (int v : t.vertices) in[static_cast<size_t>(v)] = keep(v, lev), seen[static_cast<size_t>(v)] = 0;
      std::vector<ToothCandidate> parts;
      for (int s0 : t.vertices) {
        if (!in[static_cast<size_t>(s0)] || seen[static_cast<size_t>(s0)]) continue;
        ToothCandidate u;
        stack.assign(1, s0);
        seen[static_cast<size_t>(s0)] = 1;
        while (!stack.empty()) {
          const int v = stack.back();
          stack.pop_back();
          u.vertices.push_back(v);
          for (int w : topo.vertex_neighbors(v))
            if (in[static_cast<size_t>(w)] && !seen[static_cast<size_t>(w)]) {
              seen[static_cast<size_t>(w)] = 1;
              stack.push_back(w);
            }
        }
        describe(mesh, area, arch_s, u);
        if (u.area >= options.subdivide_min_area) parts.push_back(std::move(u));
      }
      for (int v : t.vertices) in[static_cast<size_t>(v)] = 0;
      if (parts.size() < 2) {
        work.emplace_back(std::move(t), lev + 1, room);
        continue;
      }
      // Below the first depth the piece being cut lies above the crown level - the depth before: crown
      // surface, which the parts stand for (AutoSeedOptions::subdivide_room).
      std::vector<double> rooms;
      if (options.subdivide_room && lev > levels.size())
        rooms = regrown_areas(mesh, topo, area, t.vertices, parts, owner, dist);
      else
        for (const auto& u : parts) rooms.push_back(u.area);
      for (size_t u = 0; u < parts.size(); ++u) work.emplace_back(std::move(parts[u]), lev + 1, rooms[u]);
    }
  }
  // The arch curve through the crown-like pieces (their tops at the crown level), then arch positions
  // along it; pieces low below the crowns or far off the curve (gingival folds, the palate) are left out.
  std::vector<double> cand_top(cand.size(), -std::numeric_limits<double>::infinity());
  {
    std::vector<Vec3> pts;
    std::vector<double> wts;
    for (size_t i = 0; i < cand.size(); ++i) {
      for (int v : cand[i].vertices)
        cand_top[i] = std::max(cand_top[i], h[static_cast<size_t>(v)] - crown_level(v));
      pts.push_back(cand[i].centroid);
      wts.push_back(cand_top[i] > -options.crown_top_depth ? cand[i].area : 0.0);
    }
    out.curve = fit_crown_curve(fr, pts, wts);
    out.mirror_axis = mirror_axis_position(out.curve, pts, wts);
  }
  const CrownCurve& curve = out.curve;
  std::vector<double> cand_off(cand.size());
  // Per candidate, independent (their vertices are disjoint).
  tbb::parallel_for(tbb::blocked_range<size_t>(0, cand.size()), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      for (int v : cand[i].vertices)
        arch_s[static_cast<size_t>(v)] = curve.locate(mesh.positions[static_cast<size_t>(v)]).first;
      describe(mesh, area, arch_s, cand[i]);
      cand_off[i] = curve.locate(cand[i].centroid).second;
    }
  });
  {
    std::vector<size_t> keep;
    for (size_t i = 0; i < cand.size(); ++i)
      if (cand_top[i] > -options.max_top_depth && std::abs(cand_off[i]) < options.max_curve_offset)
        keep.push_back(i);
    std::vector<ToothCandidate> kept;
    std::vector<double> kt, ko, kr;
    for (size_t i : keep)
      kept.push_back(std::move(cand[i])), kt.push_back(cand_top[i]), ko.push_back(cand_off[i]),
          kr.push_back(cand_room[i]);
    cand = std::move(kept), cand_top = std::move(kt), cand_off = std::move(ko), cand_room = std::move(kr);
  }
  {
    std::vector<size_t> order(cand.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return cand[a].arch_position < cand[b].arch_position; });
    std::vector<ToothCandidate> sorted;
    std::vector<double> st, so, sr;
    for (size_t i : order)
      sorted.push_back(std::move(cand[i])), st.push_back(cand_top[i]), so.push_back(cand_off[i]),
          sr.push_back(cand_room[i]);
    cand = std::move(sorted), cand_top = std::move(st), cand_off = std::move(so), cand_room = std::move(sr);
  }
  std::vector<double> rel(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) rel[static_cast<size_t>(v)] = h[static_cast<size_t>(v)] - crown_level(v);
  for (const auto& c : cand) out.pieces.push_back(c.vertices);
  out.piece_tops = cand_top;
  out.passes = piece_passes(mesh, topo, out.pieces, rel, options.pass_max_depth, options.pass_radius);
  std::vector<ArchPiece> arch_pieces(cand.size());
  for (size_t i = 0; i < cand.size(); ++i) {
    ArchPiece& ap = arch_pieces[i];
    for (int v : cand[i].vertices) {
      ap.s.push_back(arch_s[static_cast<size_t>(v)]);
      ap.area.push_back(area[static_cast<size_t>(v)]);
    }
    // Crown-likeness: full at the crown level and on the curve, none at max_top_depth / max_curve_offset.
    const double f_top = std::clamp(
        (cand_top[i] + options.max_top_depth) / (options.max_top_depth - options.crown_top_depth), 0.0, 1.0);
    const double f_off = std::clamp((options.max_curve_offset - std::abs(cand_off[i])) /
                                        (options.max_curve_offset - options.crown_curve_offset),
                                    0.0, 1.0);
    ap.discard_cost =
        options.discard_per_area * std::min(cand_room[i], options.discard_area_cap) * f_top * f_off;
    ap.low = options.low_pieces && cand_top[i] < -options.low_piece_depth;
  }
  // Surface inside the arch, well lingual of the crowns: the palate of an upper jaw (a lower scan ends at
  // the floor of the mouth, close to the teeth).
  {
    // Inside = between the arch's ends (in its lateral extent) and more than palate_offset behind the curve.
    double inside = 0, total = 0;
    for (int v = 0; v < n; ++v) {
      const Vec3 q = fr.local(mesh.positions[static_cast<size_t>(v)]);
      total += area[static_cast<size_t>(v)];
      if (q.x() > 0.6 * (curve.x_min + 5) && q.x() < 0.6 * (curve.x_max - 5) &&
          q.y() < curve.y(q.x()) - options.palate_offset)
        inside += area[static_cast<size_t>(v)];
    }
    out.palate_fraction = total > 0 ? inside / total : 0;
  }
  out.occlusal_bend = occlusal_bend(mesh, curve, h, options.bend_band);
  // Teeth and numbers together, for the jaw given or for both (the cheaper partition wins); the midline
  // near the curve's apex or near the arch's mirror axis.
  // Grooves between crown pieces whose tops both reach the crowns (a low piece's passes say little).
  std::vector<PieceGroove> grooves;
  for (const PiecePass& pp : out.passes) {
    const double ta = cand_top[static_cast<size_t>(pp.a)], tb = cand_top[static_cast<size_t>(pp.b)];
    if (std::min(ta, tb) > -options.seed_top_depth)
      grooves.push_back({pp.a, pp.b, std::min(ta, tb) - pp.height});
  }
  PartitionOptions popt = options.partition;
  if (options.mirror_midline) popt.midline_priors.push_back(out.mirror_axis);
  ArchPartition part;
  std::optional<ArchPartition> other_part;  // jaw not given: the other jaw's partition
  if (jaw != Jaw::kUnknown) {
    part = partition_arch(arch_pieces, jaw, popt, grooves);
    out.jaw = jaw;
  } else {
    // Five cues weighed together (none decides alone): the palate (trimmed away on some scans, and a
    // filled floor of the mouth or a plaster base looks like one), the widths (lower incisors are narrow,
    // lower molars wide: the partition with the jaw's widths is the cheaper one), the bend of the occlusal
    // outline (curve of Spee: in the jaw's own frame a lower arch rises to its ends, an upper one falls
    // away), the narrow front crowns and the incisal profile (jaw_cues.hpp).
    // The two jaws' partitions are independent (partition_arch is a pure function): run side by side in
    // one scoped call, which returns when both are done (the same results as one after the other).
    ArchPartition up, lo;
    tbb::parallel_invoke([&] { up = partition_arch(arch_pieces, Jaw::kUpper, popt, grooves); },
                         [&] { lo = partition_arch(arch_pieces, Jaw::kLower, popt, grooves); });
    out.upper_cost = up.cost, out.lower_cost = lo.cost;
    std::vector<FrontPiece> front(cand.size());
    for (size_t i = 0; i < cand.size(); ++i)
      front[i] = {cand[i].arch_position, quantile_extent(arch_pieces[i].s, arch_pieces[i].area, 0.05, 0.95),
                  cand_top[i], cand_off[i]};
    out.front_narrow = front_narrow_pieces(front, out.mirror_axis, options.front);
    out.incisal_profile = incisal_profile(mesh, curve, out.mirror_axis, options.profile);
    out.jaw_score = options.jaw_bias + options.jaw_palate_weight * out.palate_fraction +
                    options.jaw_cost_weight * (lo.cost - up.cost) -
                    options.jaw_bend_weight * 1e3 * out.occlusal_bend +
                    options.jaw_front_weight * out.front_narrow;
    for (size_t k = 0; k < 3; ++k) out.jaw_score += options.jaw_profile_weights[k] * out.incisal_profile[k];
    const bool upper = out.jaw_score > 0;
    out.jaw = upper ? Jaw::kUpper : Jaw::kLower;
    part = upper ? std::move(up) : std::move(lo);
    other_part = upper ? std::move(lo) : std::move(up);
  }
  out.midline = part.midline;
  out.teeth = partition_teeth(mesh, topo, options, part, out.pieces, arch_s, area, rel, curvature.k_max);
  if (other_part) {  // find_tooth_seeds for the other jaw, from the partition made for it here
    AutoSeeds base = out;
    base.jaw = base.jaw == Jaw::kUpper ? Jaw::kLower : Jaw::kUpper;
    base.upper_cost = base.lower_cost = base.jaw_score = 0;
    base.front_narrow = 0;
    base.incisal_profile = {};
    base.teeth.clear();
    base.midline = other_part->midline;
    struct Other {
      AutoSeeds base;
      ArchPartition part;
      std::vector<double> arch_s, area, rel;
    };
    const auto other = std::make_shared<const Other>(
        Other{std::move(base), std::move(*other_part), std::move(arch_s), area, std::move(rel)});
    out.other_jaw = [&mesh, &topo, &curvature, options, other]() {
      AutoSeeds o = other->base;
      o.teeth = partition_teeth(mesh, topo, options, other->part, o.pieces, other->arch_s, other->area,
                                other->rel, curvature.k_max);
      return o;
    };
  }
  return out;
}

}  // namespace orthoset
