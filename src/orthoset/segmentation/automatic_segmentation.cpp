#include "orthoset/segmentation/automatic_segmentation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <span>

#include <tbb/parallel_invoke.h>

#include "orthoset/segmentation/crown_shape.hpp"
#include "orthoset/segmentation/edge_distance.hpp"
#include "orthoset/segmentation/feature_region.hpp"
#include "orthoset/segmentation/final_flood.hpp"
#include "orthoset/segmentation/jaw_cues.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"

namespace orthoset {
namespace {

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

// mm: the most a second-pass seed of tooth `fdi` may have as its free radius by its type
// (AutomaticOptions::front_free_share; unlimited behind the canines).
double front_free_radius(int fdi, const AutomaticOptions& o) {
  const double share = o.front_free_share;
  if (share <= 0 || fdi % 10 < 1 || fdi % 10 > 3) return std::numeric_limits<double>::infinity();
  return share * mean_crown_width(fdi);
}

// mm: the free radius that keeps a seed at `vertex` within its region's distance to the gingiva (`to_gum`,
// distance_to_gingiva) less AutomaticOptions::gum_clearance, at most `limit`; -1 (no limit) when
// gum_clearance < 0. The second pass, the final flood and the clicked seeds cap their free disks with it.
double gum_free_radius(std::span<const double> to_gum, int vertex, double limit, const AutomaticOptions& o) {
  if (o.gum_clearance < 0) return -1.0;
  return std::max(0.0, std::min(to_gum[static_cast<size_t>(vertex)] - o.gum_clearance, limit));
}

// The second pass's seeds (AutomaticOptions::reseed_at_centres), from the first pass's labels.
std::vector<ToothSeed> centred_seeds(const ToothSegmenter& seg, const AutoSeeds& found,
                                     const AutomaticOptions& o) {
  const Mesh& mesh = seg.mesh();
  const std::vector<int>& labels = seg.labels();
  std::map<int, size_t> tooth_of;  // FDI -> index into found.teeth
  for (size_t i = 0; i < found.teeth.size(); ++i) tooth_of[found.teeth[i].fdi] = i;
  // The depth in the regions and the distance to the gingiva (below) are independent: computed side by side.
  std::vector<double> depth, to_gum;
  tbb::parallel_invoke([&] { depth = depth_in_region(mesh, seg.topology(), labels); },
                       [&] { to_gum = distance_to_gingiva(mesh, seg.topology(), labels); });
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
  std::vector<ToothSeed> out;
  for (size_t t = 0; t < found.teeth.size(); ++t)
    if (best[t] >= 0)
      out.push_back({best[t], found.teeth[t].fdi,
                     gum_free_radius(to_gum, best[t], front_free_radius(found.teeth[t].fdi, o), o)});
  return out;
}

// The vertex of `piece` (not empty) nearest to `c`.
int nearest_vertex(const Mesh& mesh, const std::vector<int>& piece, const Vec3& c) {
  int seed = piece.front();
  double best = std::numeric_limits<double>::infinity();
  for (int v : piece) {
    const double d = (mesh.positions[static_cast<size_t>(v)] - c).squaredNorm();
    if (d < best) best = d, seed = v;
  }
  return seed;
}

// Crown pieces the partition left out that the first pass gave to the gingiva, in a gap of the numbering
// (AutomaticOptions::add_unclaimed_pieces): one seed each, numbered with the free number there.
std::vector<ToothSeed> unclaimed_teeth(const ToothSegmenter& seg, const AutoSeeds& found,
                                       std::span<const double> area, const AutomaticOptions& o) {
  const Mesh& mesh = seg.mesh();
  const std::vector<int>& labels = seg.labels();
  std::vector<ToothSeed> out;
  if (found.teeth.size() < 2) return out;
  std::vector<char> in_tooth(labels.size(), 0);
  for (const auto& t : found.teeth)
    for (int v : t.vertices) in_tooth[static_cast<size_t>(v)] = 1;
  // Slots along the arch: 17..11 -> -7..-1, 21..27 -> 1..7 (41..47 -> -7..-1, 31..37 -> 1..7 for the
  // lower jaw, which faces the other way); `dir` = whether slots grow with the arch position.
  auto slot = [](int fdi) {
    const int q = fdi / 10, p = fdi % 10;
    return (q == 1 || q == 4) ? -p : p;
  };
  double corr = 0;
  for (const auto& t : found.teeth) corr += t.arch_position * slot(t.fdi);
  const int dir = corr >= 0 ? 1 : -1;
  const bool upper = found.teeth.front().fdi / 10 <= 2;
  auto fdi_of = [&](int sl) { return sl < 0 ? (upper ? 10 : 40) - sl : (upper ? 20 : 30) + sl; };
  std::vector<std::pair<double, int>> taken;  // (arch position, slot)
  for (const auto& t : found.teeth) taken.emplace_back(t.arch_position, slot(t.fdi));
  std::sort(taken.begin(), taken.end());
  std::vector<int> used;
  for (size_t i = 0; i < found.pieces.size(); ++i) {
    const std::vector<int>& piece = found.pieces[i];
    if (found.piece_tops[i] < -o.unclaimed_top_depth) continue;
    double a = 0, gum = 0;
    Vec3 c = Vec3::Zero();
    bool free = true;
    for (int v : piece) {
      const auto u = static_cast<size_t>(v);
      free = free && !in_tooth[u];
      a += area[u];
      c += area[u] * mesh.positions[u];
      if (labels[u] == 0) gum += area[u];
    }
    if (!free || a < o.unclaimed_min_area || gum < 0.8 * a) continue;
    c /= a;
    const auto [s, off] = found.curve.locate(c);
    if (std::abs(off) > o.seeding.crown_curve_offset) continue;
    // Its neighbours along the arch, and the free slots between them.
    const auto next = std::lower_bound(taken.begin(), taken.end(), std::pair{s, -1000});
    // Between two teeth only: behind the last molars the pieces are mostly gingiva (retromolar pad, the
    // scan's end).
    if (next == taken.end() || next == taken.begin()) continue;
    if (next->first - s < o.unclaimed_clearance || s - std::prev(next)->first < o.unclaimed_clearance)
      continue;
    const int lo = std::prev(next)->second, hi = next->second;
    if ((hi - lo) * dir <= 1) continue;  // no number between them (or the teeth are out of order)
    int chosen = 0, count = 0;
    bool centrals = true;  // the free numbers are the two central incisors
    for (int sl = lo + dir; sl != hi; sl += dir)
      if (sl != 0 && std::find(used.begin(), used.end(), sl) == used.end()) {
        if (count++ == 0) chosen = sl;
        centrals = centrals && (sl == 1 || sl == -1);
      }
    // Both central incisors free: the piece takes the one on its side of the midline.
    if (count == 2 && centrals && std::abs(s - found.midline) > o.unclaimed_midline_clearance)
      chosen = (s - found.midline) * dir > 0 ? 1 : -1, count = 1;
    if (count != 1) continue;  // the gap's number is ambiguous
    used.push_back(chosen);
    out.push_back({nearest_vertex(mesh, piece, c), fdi_of(chosen)});
  }
  return out;
}

// Molars the partition left out behind the last tooth of a side (AutomaticOptions::add_end_molars): the
// pieces there that look like cusps and lie no higher than that tooth form one tooth with the next number.
std::vector<ToothSeed> end_molars(const ToothSegmenter& seg, const AutoSeeds& found,
                                  std::span<const double> area, const AutomaticOptions& o) {
  const Mesh& mesh = seg.mesh();
  const std::vector<int>& labels = seg.labels();
  const Curvature& curv = seg.curvature();
  std::vector<ToothSeed> out;
  if (found.teeth.size() < 2) return out;
  auto height = [&](int v) { return found.frame.local(mesh.positions[static_cast<size_t>(v)]).z(); };
  // found.teeth is ordered along the arch: its ends are the last teeth of the two sides.
  for (const ToothCandidate* last : {&found.teeth.front(), &found.teeth.back()}) {
    const int p = last->fdi % 10, q = last->fdi / 10;
    if (p < 6 || p >= 8) continue;  // only molars behind a molar
    const double dir = last == &found.teeth.front() ? -1.0 : 1.0;
    const double end = dir < 0 ? last->arch_min : last->arch_max;
    double last_top = -std::numeric_limits<double>::infinity();
    for (int v : last->vertices) last_top = std::max(last_top, height(v));
    std::vector<int> seeds;
    for (size_t i = 0; i < found.pieces.size(); ++i) {
      if (found.piece_tops[i] < -o.end_molar_top_depth) continue;
      const std::vector<int>& piece = found.pieces[i];
      double a = 0, gum = 0, kmax = 0, kmin = 0, top = -std::numeric_limits<double>::infinity();
      Vec3 c = Vec3::Zero();
      for (int v : piece) {
        const auto u = static_cast<size_t>(v);
        a += area[u];
        c += area[u] * mesh.positions[u];
        kmax += area[u] * curv.k_max[u], kmin += area[u] * curv.k_min[u];
        top = std::max(top, height(v));
        if (labels[u] == 0) gum += area[u];
      }
      if (a < o.unclaimed_min_area || gum < 0.8 * a || kmax < o.end_molar_min_kmax * a || kmin <= 0 ||
          top > last_top + o.end_molar_rise)
        continue;
      c /= a;
      const auto [s, off] = found.curve.locate(c);
      const double beyond = dir * (s - end);
      if (std::abs(off) > o.seeding.crown_curve_offset || beyond <= 0 || beyond > o.end_molar_reach) continue;
      seeds.push_back(nearest_vertex(mesh, piece, c));
    }
    for (int v : seeds) out.push_back({v, q * 10 + p + 1});
  }
  return out;
}

// Lower incisors and canines whose region spans two crowns (AutomaticOptions::split_wide_incisors): the
// seeds with each such tooth cut in two, or empty when none is.
std::vector<ToothSeed> split_wide_incisors(const ToothSegmenter& seg, const AutoSeeds& found,
                                           std::span<const double> area, const AutomaticOptions& o) {
  const CrownWidths& lower_width = mean_crown_widths(Jaw::kLower);  // mm: lower teeth 1..3 at [0..2]
  const Mesh& mesh = seg.mesh();
  const std::vector<int>& labels = seg.labels();
  std::map<int, std::vector<int>> region;
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] > 0) region[labels[v]].push_back(static_cast<int>(v));
  std::vector<ToothSeed> seeds = seg.seeds();
  struct Split {
    double cut;               // mm of arch
    int fdi, lo_fdi, hi_fdi;  // the tooth, and the numbers of its halves below and above the cut
  };
  std::vector<Split> halves;
  std::set<int> taken;
  std::map<int, double> side;  // quadrant -> mean arch position of its other teeth minus the midline
  {
    std::map<int, std::pair<double, int>> sum;
    for (const ToothCandidate& t : found.teeth) {
      auto& e = sum[t.fdi / 10];
      e.first += t.arch_position - found.midline, ++e.second;
    }
    for (const auto& [quadrant, e] : sum) side[quadrant] = e.first / e.second;
  }
  for (const auto& [fdi, vs] : region) taken.insert(fdi);
  for (const auto& [fdi, vs] : region) {
    const int q = fdi / 10, p = fdi % 10;
    if ((q != 3 && q != 4) || p < 1 || p > 3) continue;
    std::vector<double> s(vs.size()), a(vs.size());
    std::vector<std::pair<double, int>> order(vs.size());
    for (size_t i = 0; i < vs.size(); ++i) {
      s[i] = found.curve.locate(mesh.positions[static_cast<size_t>(vs[i])]).first;
      a[i] = area[static_cast<size_t>(vs[i])];
      order[i] = {s[i], vs[i]};
    }
    if (quantile_extent(s, a, 0.05, 0.95) <= o.wide_incisor_share * lower_width[static_cast<size_t>(p - 1)])
      continue;
    std::sort(order.begin(), order.end());
    double total = 0, acc = 0, cut = order.front().first;
    for (double x : a) total += x;
    for (const auto& [sv, v] : order) {
      acc += area[static_cast<size_t>(v)];
      if (acc >= 0.5 * total) {
        cut = sv;
        break;
      }
    }
    // The other number: the other central incisor across the midline, else the free neighbour.
    const int other_q = q == 3 ? 4 : 3;
    int other = 0;
    if (p == 1 && std::abs(cut - found.midline) < o.wide_incisor_midline && !taken.count(other_q * 10 + 1))
      other = other_q * 10 + 1;
    else {
      const bool mesial = p > 1 && !taken.count(q * 10 + p - 1), distal = !taken.count(q * 10 + p + 1);
      if (mesial == distal) continue;  // none free, or which one is not clear
      other = q * 10 + (mesial ? p - 1 : p + 1);
    }
    double s_lo = 0, s_hi = 0, a_lo = 0, a_hi = 0;
    for (const auto& [sv, v] : order) {
      const double w = area[static_cast<size_t>(v)];
      (sv < cut ? s_lo : s_hi) += w * sv;
      (sv < cut ? a_lo : a_hi) += w;
    }
    if (a_lo <= 0 || a_hi <= 0) continue;
    // Which half is which: across the midline, the half on the other quadrant's side takes its number;
    // on one side, the half nearer the midline takes the number nearer the midline.
    bool lo_other = false;
    if (other / 10 != q) {
      const auto it = side.find(q);
      if (it == side.end()) continue;
      lo_other = it->second > 0;  // this quadrant lies above the midline: the low half is the other's
    } else {
      const bool lo_mesial = std::abs(s_lo / a_lo - found.midline) < std::abs(s_hi / a_hi - found.midline);
      lo_other = lo_mesial == (other % 10 < p);
    }
    const int lo_fdi = lo_other ? other : fdi;
    halves.push_back({cut, fdi, lo_fdi, lo_fdi == other ? fdi : other});
    taken.insert(other);
  }
  if (halves.empty()) return {};
  // Each half is seeded at its most central vertex (seeds_from_labels.hpp).
  std::vector<int> part(labels.size(), 0);
  for (size_t k = 0; k < halves.size(); ++k)
    for (int v : region.at(halves[k].fdi)) {
      const double sv = found.curve.locate(mesh.positions[static_cast<size_t>(v)]).first;
      part[static_cast<size_t>(v)] = static_cast<int>(2 * k + (sv < halves[k].cut ? 1 : 2));
    }
  for (const Split& h : halves) std::erase_if(seeds, [&](const ToothSeed& t) { return t.fdi == h.fdi; });
  for (const auto& c : central_vertices(mesh, seg.topology(), part)) {
    const Split& h = halves[static_cast<size_t>((c.label - 1) / 2)];
    seeds.push_back({c.vertex, c.label % 2 == 1 ? h.lo_fdi : h.hi_fdi});
  }
  return seeds;
}

// The seeds with every first-pass seed of a tooth that the later pass gave to the gingiva (or whose piece
// it gave there in part) added back to that tooth, with the first pass's free radius, when its piece is high
// and convex like cusps and the tooth stays one crown wide (AutomaticOptions::regain_seeded_parts); empty
// when none is.
std::vector<ToothSeed> with_regained_parts(const ToothSegmenter& seg, const AutoSeeds& found,
                                           std::span<const double> area, const std::vector<ToothSeed>& first,
                                           double first_free, const AutomaticOptions& o) {
  const std::vector<int>& labels = seg.labels();
  const Curvature& curv = seg.curvature();
  std::vector<int> piece_of(labels.size(), -1);
  for (size_t k = 0; k < found.pieces.size(); ++k)
    for (int v : found.pieces[k]) piece_of[static_cast<size_t>(v)] = static_cast<int>(k);
  std::vector<ToothSeed> seeds = seg.seeds();
  std::set<int> numbers;
  for (const ToothSeed& t : seeds) numbers.insert(t.fdi);
  bool regained = false;
  for (const ToothSeed& f : first) {
    const int k = piece_of[static_cast<size_t>(f.vertex)];
    if (!numbers.count(f.fdi) || k < 0 ||
        found.piece_tops[static_cast<size_t>(k)] < -o.seeding.crown_top_depth)
      continue;
    double a = 0, kmax = 0, gum = 0;
    for (int v : found.pieces[static_cast<size_t>(k)]) {
      const auto u = static_cast<size_t>(v);
      a += area[u], kmax += area[u] * curv.k_max[u];
      if (labels[u] == 0) gum += area[u];
    }
    const int at = labels[static_cast<size_t>(f.vertex)];
    if (at != 0 && (at != f.fdi || gum < o.regain_piece_share * a)) continue;
    if (a <= 0 || kmax < o.regain_min_kmax * a) continue;
    // The tooth's region with the part must still be one crown wide along the arch.
    std::vector<double> s, w;
    for (size_t v = 0; v < labels.size(); ++v)
      if (labels[v] == f.fdi || piece_of[v] == k)
        s.push_back(found.curve.locate(seg.mesh().positions[v]).first), w.push_back(area[v]);
    if (quantile_extent(s, w, 0.05, 0.95) > o.regain_max_share * mean_crown_width(f.fdi)) continue;
    seeds.push_back({f.vertex, f.fdi, first_free});
    regained = true;
  }
  return regained ? seeds : std::vector<ToothSeed>{};
}

// Each tooth's area (mm²) by its FDI number, from the segmenter's labels.
std::map<int, double> tooth_areas(const ToothSegmenter& seg, std::span<const double> area) {
  const std::vector<int>& labels = seg.labels();
  std::map<int, double> region;
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] > 0) region[labels[v]] += area[v];
  return region;
}

struct GrownTooth {
  int fdi;
  Vec3 centroid;  ///< mm
  double area;    ///< mm²
  double s;       ///< mm along the crown curve
};

// The segmenter's teeth with a permanent tooth's number (mean_crown_width > 0), ordered along the crown
// curve.
std::vector<GrownTooth> grown_teeth(const ToothSegmenter& seg, std::span<const double> area,
                                    const AutoSeeds& found) {
  const Mesh& mesh = seg.mesh();
  const std::vector<int>& labels = seg.labels();
  std::map<int, std::pair<Vec3, double>> region;  // FDI -> (area-weighted sum of positions, area)
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] > 0) {
      auto [r, fresh] = region.try_emplace(labels[v], Vec3::Zero(), 0.0);
      r->second.first += area[v] * mesh.positions[v], r->second.second += area[v];
    }
  std::vector<GrownTooth> teeth;
  for (const auto& [fdi, r] : region)
    if (r.second > 0 && mean_crown_width(fdi) > 0) {
      const Vec3 c = r.first / r.second;
      teeth.push_back({fdi, c, r.second, found.curve.locate(c).first});
    }
  std::sort(teeth.begin(), teeth.end(), [](const GrownTooth& a, const GrownTooth& b) { return a.s < b.s; });
  return teeth;
}

// Which neighbouring pairs of grown teeth merged_split_crowns takes for one crown grown from two numbers.
enum class SplitCrownPairs {
  kClose,      // closer in 3-D than split_crown_share of their spacing, or two halves (split_half_share,
               // split_half_area; AutomaticOptions::merge_split_crowns)
  kAlongArch,  // of one side, closer along the crown curve than split_arch_share of their spacing
};

// The seeds with the crowns grown from two numbers merged (the pairs `pairs` selects), or empty when there
// is none.
std::vector<ToothSeed> merged_split_crowns(const ToothSegmenter& seg, const AutoSeeds& found,
                                           std::span<const double> area, const AutomaticOptions& o,
                                           SplitCrownPairs pairs) {
  using Tooth = GrownTooth;
  std::vector<Tooth> teeth = grown_teeth(seg, area, found);
  // Neighbouring pairs closer than split_crown_share of their spacing (or than split_half_share when
  // both are small against the same numbers on the other side), nearest first; a tooth in one merge.
  std::map<int, double> area_of;
  for (const Tooth& t : teeth) area_of[t.fdi] = t.area;
  auto mirror_area = [&](int fdi) {
    static constexpr std::array<int, 5> kMirror{0, 2, 1, 4, 3};  // quadrant -> the other side's
    const auto it = area_of.find(kMirror[static_cast<size_t>(fdi / 10 % 5)] * 10 + fdi % 10);
    return it == area_of.end() ? 0.0 : it->second;
  };
  std::vector<std::pair<double, size_t>> close;
  for (size_t i = 0; i + 1 < teeth.size(); ++i) {
    const Tooth &a = teeth[i], &b = teeth[i + 1];
    const double spacing = 0.5 * (mean_crown_width(a.fdi) + mean_crown_width(b.fdi));
    const double share = (a.centroid - b.centroid).norm() / spacing;
    const double mirror = std::max(mirror_area(a.fdi), mirror_area(b.fdi));
    const bool halves = a.fdi / 10 == b.fdi / 10 && share < o.split_half_share &&
                        std::max(a.area, b.area) < o.split_half_area * mirror;
    const bool stacked = a.fdi / 10 == b.fdi / 10 && std::abs(a.s - b.s) < o.split_arch_share * spacing;
    const bool taken =
        pairs == SplitCrownPairs::kAlongArch ? stacked : (share < o.split_crown_share || halves);
    if (taken) close.emplace_back(share, i);
  }
  if (close.empty()) return {};
  std::sort(close.begin(), close.end());
  std::vector<ToothSeed> seeds = seg.seeds();
  std::vector<char> used(teeth.size(), 0);
  std::set<int> renumber;  // quadrants
  for (const auto& [share, i] : close) {
    if (used[i] || used[i + 1]) continue;
    used[i] = used[i + 1] = 1;
    Tooth &a = teeth[i], &b = teeth[i + 1];
    // The number kept and the one given up.
    const bool speck = std::min(a.area, b.area) < o.split_crown_speck * std::max(a.area, b.area);
    const bool ordered = !speck && a.fdi / 10 == b.fdi / 10;
    const int kept = ordered ? std::min(a.fdi, b.fdi) : (a.area >= b.area ? a.fdi : b.fdi);
    const int gone = kept == a.fdi ? b.fdi : a.fdi;
    Tooth& k = kept == a.fdi ? a : b;
    Tooth& g = kept == a.fdi ? b : a;
    k.centroid = (k.area * k.centroid + g.area * g.centroid) / (k.area + g.area), k.area += g.area;
    k.s = found.curve.locate(k.centroid).first;
    g.fdi = 0;
    if (ordered) renumber.insert(gone / 10);
    for (ToothSeed& sd : seeds)
      if (sd.fdi == gone) sd.fdi = kept;
  }
  // The sides where a crown lost a number are numbered again from the spacing of their teeth: the
  // split had used one number too many, and the side may have skipped one behind it to make up for it.
  for (const int q : renumber) {
    std::vector<const Tooth*> side;
    for (const Tooth& t : teeth)
      if (t.fdi / 10 == q) side.push_back(&t);
    std::sort(side.begin(), side.end(), [&](const Tooth* x, const Tooth* y) {
      return std::abs(x->s - found.midline) < std::abs(y->s - found.midline);
    });
    // The midline's point on the crown curve: the arc-length table's x whose arc length is nearest.
    const CrownCurve& curve = found.curve;
    size_t im = 0;
    for (size_t j = 0; j < curve.arc.size(); ++j)
      if (std::abs(curve.arc[j] - found.midline) < std::abs(curve.arc[im] - found.midline)) im = j;
    const double xm = curve.x_min + static_cast<double>(im) * curve.step;
    const Vec3 mid = curve.frame.origin + xm * curve.frame.lateral + curve.y(xm) * curve.frame.anterior;
    std::vector<Vec3> centroids;
    for (const Tooth* t : side) centroids.push_back(t->centroid);
    const std::vector<int> pos =
        number_side_by_spacing(centroids, mid, curve.frame.occlusal, q <= 2 ? Jaw::kUpper : Jaw::kLower,
                               {.skip_cost = o.renumber_skip_cost});
    if (pos.empty()) continue;
    std::map<int, int> to;
    for (size_t i = 0; i < side.size(); ++i) to[side[i]->fdi] = q * 10 + pos[i];
    for (ToothSeed& sd : seeds)
      if (const auto it = to.find(sd.fdi); it != to.end()) sd.fdi = it->second;
  }
  return seeds;
}

// The seeds without the teeth whose region is a speck (AutomaticOptions::min_tooth_area) or flat
// (flat_tooth_max_kmax) and, with drop_flat_third_molars, the third molars whose region is flat; empty
// when there is none.
std::vector<ToothSeed> without_non_crowns(const ToothSegmenter& seg, std::span<const double> area,
                                          const AutomaticOptions& o) {
  const std::vector<int>& labels = seg.labels();
  const Curvature& curv = seg.curvature();
  std::map<int, std::array<double, 3>> sum;  // FDI -> (area, area x k_max, area x k_min)
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] > 0) {
      auto& t = sum[labels[v]];
      t[0] += area[v], t[1] += area[v] * curv.k_max[v], t[2] += area[v] * curv.k_min[v];
    }
  // A third molar with flat_molar_crown_share of its second molar's area is a crown by its size.
  const auto molar_sized = [&](int fdi) {
    const auto second = sum.find(fdi - 1);
    return o.flat_molar_crown_share > 0 && second != sum.end() &&
           sum.at(fdi)[0] >= o.flat_molar_crown_share * second->second[0];
  };
  std::set<int> flat;
  for (const auto& [fdi, t] : sum)
    if (t[0] < o.min_tooth_area || t[1] < o.flat_tooth_max_kmax * t[0] ||
        (o.drop_flat_third_molars && fdi % 10 == 8 &&
         (t[1] < o.flat_molar_max_kmax * t[0] || (t[2] > o.flat_molar_max_kmin * t[0] && !molar_sized(fdi)))))
      flat.insert(fdi);
  if (flat.empty()) return {};
  std::vector<ToothSeed> seeds = seg.seeds();
  std::erase_if(seeds, [&](const ToothSeed& t) { return flat.count(t.fdi) > 0; });
  return seeds;
}

// Gives each tooth numbered `from` the number `dest` (`to`: from -> dest) in two steps, so that a new number
// never collides with an old one. Returns whether any number changed.
bool relabelled(ToothSegmenter& seg, const std::map<int, int>& to) {
  bool changed = false;
  for (const auto& [from, dest] : to) changed = changed || from != dest;
  if (!changed) return false;
  for (const auto& [from, dest] : to) seg.relabel(from, 3000 + from);
  for (const auto& [from, dest] : to) seg.relabel(3000 + from, dest);
  return true;
}

// A region between two teeth that is small against both and concave (AutomaticOptions::drop_gum_fragments)
// goes to the gingiva, and its side is numbered again from its spacing with its first tooth's position
// kept. Returns whether any tooth went.
bool dropped_gum_fragments(ToothSegmenter& seg, std::span<const double> area, const AutoSeeds& found,
                           const AutomaticOptions& o) {
  const std::vector<GrownTooth> teeth = grown_teeth(seg, area, found);
  const size_t n = teeth.size();
  if (n < 3) return false;
  const std::vector<int>& labels = seg.labels();
  const Curvature& curv = seg.curvature();
  std::map<int, double> kmin;  // FDI -> area x k_min
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] > 0) kmin[labels[v]] += area[v] * curv.k_min[v];
  std::set<int> gone, sides;
  for (size_t i = 1; i + 1 < n; ++i) {
    const GrownTooth& t = teeth[i];
    if (t.fdi % 10 == 8 || t.area <= 0) continue;
    const double smaller = std::min(teeth[i - 1].area, teeth[i + 1].area);
    if (t.area < o.gum_fragment_share * smaller && kmin[t.fdi] < o.gum_fragment_max_kmin * t.area)
      gone.insert(t.fdi), sides.insert(t.fdi / 10);
  }
  if (gone.empty()) return false;
  std::vector<ToothSeed> seeds = seg.seeds();
  std::erase_if(seeds, [&](const ToothSeed& t) { return gone.count(t.fdi) > 0; });
  seg.set_centred_seeds(std::move(seeds));
  // The sides that lost a tooth, numbered again from the midline (the point between the teeth next to it
  // on either side), their first tooth keeping its position.
  std::vector<GrownTooth> kept = grown_teeth(seg, area, found);
  std::map<int, int> to;
  for (const int q : sides) {
    std::vector<const GrownTooth*> side, other;
    for (const GrownTooth& g : kept) (g.fdi / 10 == q ? side : other).push_back(&g);
    auto by_midline = [&](const GrownTooth* x, const GrownTooth* y) {
      return std::abs(x->s - found.midline) < std::abs(y->s - found.midline);
    };
    std::sort(side.begin(), side.end(), by_midline);
    std::sort(other.begin(), other.end(), by_midline);
    if (side.empty() || other.empty()) continue;
    const Vec3 mid = 0.5 * (side.front()->centroid + other.front()->centroid);
    std::vector<Vec3> centroids;
    for (const GrownTooth* g : side) centroids.push_back(g->centroid);
    const std::vector<int> pos =
        number_side_by_spacing(centroids, mid, found.curve.frame.occlusal, found.jaw,
                               {.skip_cost = o.renumber_skip_cost, .first_position = side.front()->fdi % 10});
    if (pos.empty()) continue;
    for (size_t j = 0; j < side.size(); ++j) to[side[j]->fdi] = q * 10 + pos[j];
  }
  relabelled(seg, to);
  return true;
}

// The last tooth of a side whose region is small against the tooth before it and whose outline does not
// run along a concave groove (AutomaticOptions::drop_gum_ends) goes to the gingiva. Returns whether any
// tooth went.
bool dropped_gum_ends(ToothSegmenter& seg, std::span<const double> area, const AutoSeeds& found,
                      const AutomaticOptions& o) {
  const std::vector<GrownTooth> teeth = grown_teeth(seg, area, found);
  const std::vector<int>& labels = seg.labels();
  const MeshTopology& topo = seg.topology();
  const Curvature& curv = seg.curvature();
  std::map<int, std::pair<double, double>> outline;  // FDI -> (outline area, outline area x k_min)
  for (size_t v = 0; v < labels.size(); ++v) {
    if (labels[v] <= 0) continue;
    bool edge = false;  // the scan's border is no outline: its curvature is unreliable
    for (int w : topo.vertex_neighbors(static_cast<int>(v)))
      edge = edge || labels[static_cast<size_t>(w)] != labels[v];
    if (!edge) continue;
    auto& t = outline[labels[v]];
    t.first += area[v], t.second += area[v] * curv.k_min[v];
  }
  std::map<int, std::vector<const GrownTooth*>> sides;  // quadrant -> teeth from the midline outwards
  for (const GrownTooth& g : teeth) sides[g.fdi / 10].push_back(&g);
  std::set<int> gone;
  for (auto& [q, side] : sides) {
    if (side.size() < 2) continue;
    std::sort(side.begin(), side.end(), [&](const GrownTooth* x, const GrownTooth* y) {
      return std::abs(x->s - found.midline) < std::abs(y->s - found.midline);
    });
    const GrownTooth& last = *side.back();
    const GrownTooth& before = *side[side.size() - 2];
    const auto it = outline.find(last.fdi);
    if (it == outline.end() || it->second.first <= 0) continue;
    if (last.area < o.gum_end_share * before.area &&
        it->second.second > o.gum_end_min_outline_kmin * it->second.first)
      gone.insert(last.fdi);
  }
  if (gone.empty()) return false;
  std::vector<ToothSeed> seeds = seg.seeds();
  std::erase_if(seeds, [&](const ToothSeed& t) { return gone.count(t.fdi) > 0; });
  seg.set_centred_seeds(std::move(seeds));
  return true;
}

// A side that skips a position between two of its teeth where its spacing has no room for a tooth while
// the other side has one there (AutomaticOptions::close_unspaced_gaps) is numbered again from its spacing,
// its first tooth's position kept. Returns whether any number changed.
bool renumbered_unspaced_gaps(ToothSegmenter& seg, std::span<const double> area, const AutoSeeds& found,
                              const AutomaticOptions& o) {
  if (found.jaw != Jaw::kUpper && found.jaw != Jaw::kLower) return false;
  const std::vector<GrownTooth> teeth = grown_teeth(seg, area, found);
  std::map<int, std::vector<const GrownTooth*>> sides;  // quadrant -> teeth by number (from the midline)
  for (const GrownTooth& g : teeth) sides[g.fdi / 10].push_back(&g);
  if (sides.size() != 2) return false;
  for (auto& [q, side] : sides)
    std::sort(side.begin(), side.end(),
              [](const GrownTooth* x, const GrownTooth* y) { return x->fdi < y->fdi; });
  const Vec3 mid = 0.5 * (sides.begin()->second.front()->centroid + sides.rbegin()->second.front()->centroid);
  std::map<int, int> to;
  for (const auto& [q, side] : sides) {
    const auto& other = q == sides.begin()->first ? sides.rbegin()->second : sides.begin()->second;
    std::set<int> there;
    for (const GrownTooth* g : other) there.insert(g->fdi % 10);
    // A position skipped between two teeth of this side that the other side has.
    bool skip = false;
    for (size_t i = 1; i < side.size(); ++i)
      for (int p = side[i - 1]->fdi % 10 + 1; p < side[i]->fdi % 10; ++p) skip = skip || there.count(p) > 0;
    if (!skip) continue;
    std::vector<Vec3> centroids;
    std::vector<int> now;
    for (const GrownTooth* g : side) centroids.push_back(g->centroid), now.push_back(g->fdi % 10);
    const SpacingNumberingOptions so{.skip_cost = o.renumber_skip_cost, .first_position = now.front()};
    const SpacingNumbering fit =
        fit_side_by_spacing(centroids, mid, found.curve.frame.occlusal, found.jaw, so);
    if (fit.positions.empty()) continue;
    bool closed = true;  // the fit skips no position between two teeth
    for (size_t i = 1; i < fit.positions.size(); ++i)
      closed = closed && fit.positions[i] == fit.positions[i - 1] + 1;
    const double cost = spacing_cost(centroids, mid, found.curve.frame.occlusal, found.jaw, now, so);
    if (!closed || cost - fit.cost < o.unspaced_gap_cost) continue;
    for (size_t i = 0; i < side.size(); ++i) to[side[i]->fdi] = q * 10 + fit.positions[i];
  }
  return relabelled(seg, to);
}

// The side of the midline (0: teeth [0, m) of `teeth`, ordered along the arch; 1: [m, n)) that lacks a tooth
// in front of its first molar while the other has one too many (AutomaticOptions::midline_by_first_molars),
// or -1.
int side_short_of_a_tooth(const std::vector<GrownTooth>& teeth, size_t m, const AutomaticOptions& o) {
  std::array<std::vector<const GrownTooth*>, 2> side;  // from the midline outwards
  for (size_t i = m; i-- > 0;) side[0].push_back(&teeth[i]);
  for (size_t i = m; i < teeth.size(); ++i) side[1].push_back(&teeth[i]);
  // Whether side t's j-th tooth has at least `share` of the largest area before it.
  auto jumps = [&](size_t t, size_t j, double share) {
    double before = 0;
    for (size_t i = 0; i < j; ++i) before = std::max(before, side[t][i]->area);
    return side[t][j]->area >= share * before;
  };
  for (size_t t = 0; t < 2; ++t) {
    const size_t u = 1 - t;
    if (side[t].size() < 5 || side[u].size() < 6 || side[u][0]->fdi % 10 != 1) continue;
    bool numbered = true;
    for (size_t i = 0; i < 5; ++i) numbered = numbered && side[t][i]->fdi % 10 == static_cast<int>(i) + 1;
    if (numbered && jumps(t, 4, o.first_molar_share) && !jumps(t, 3, o.first_molar_share) &&
        !jumps(u, 3, o.premolar_share) && !jumps(u, 4, o.premolar_share))
      return static_cast<int>(t);
  }
  return -1;
}

// Upper central incisors are the widest front teeth (AutomaticOptions::number_centrals_by_area): the
// regions' areas decide which two neighbouring teeth are the centrals and whether the tooth next to the
// midline is a central or a lateral (in a lower jaw it is a central when the other side has one); the
// sides that change are numbered again from their spacing, from that tooth's position on. Returns whether
// any number changed.
bool renumbered_by_central_areas(ToothSegmenter& seg, std::span<const double> area, const AutoSeeds& found,
                                 const AutomaticOptions& o) {
  if (found.jaw != Jaw::kUpper && found.jaw != Jaw::kLower) return false;
  const bool upper = found.jaw == Jaw::kUpper;
  const std::vector<GrownTooth> teeth = grown_teeth(seg, area, found);
  // The arch must run from one quadrant to the other: [0, m) in the first teeth's quadrant, [m, n) in the
  // other's.
  const size_t n = teeth.size();
  if (n < 4) return false;
  const int q_lo = teeth.front().fdi / 10;
  size_t m = 0;
  while (m < n && teeth[m].fdi / 10 == q_lo) ++m;
  for (size_t i = m; i < n; ++i)
    if (teeth[i].fdi / 10 == q_lo) return false;
  if (m < 2 || m + 2 > n) return false;
  auto a = [&](size_t i) { return teeth[i].area; };
  // The centrals between k - 1 and k: the smaller of the two against the larger of their neighbours.
  auto score = [&](size_t k) {
    const double outer = std::max(k >= 2 ? a(k - 2) : 0.0, k + 1 < n ? a(k + 1) : 0.0);
    return outer > 0 ? std::min(a(k - 1), a(k)) / outer : 0.0;
  };
  size_t k = m;
  const int short_side = o.midline_by_first_molars ? side_short_of_a_tooth(teeth, m, o) : -1;
  if (short_side >= 0)
    k = short_side == 0 ? m + 1 : m - 1;
  else if (o.number_centrals_by_area)
    for (const size_t c : {m - 1, m + 1})
      if (upper && c >= 1 && c < n && score(c) >= o.central_shift_ratio && score(c) > score(k)) k = c;
  // First positions of the two sides ([0, k) and [k, n)); 0 = as they are.
  std::array<int, 2> first{0, 0};
  if (k != m) {
    first = {1, 1};
  } else if (o.number_centrals_by_area) {
    // The midline stays; a side whose first tooth is not numbered 1 while the other's is: a central when it
    // is about as large as the other central (much larger, it holds two crowns), a lateral when clearly
    // smaller (a region over two crowns says nothing: the other central must not be much larger than the
    // canines and premolars).
    for (size_t side = 0; side < 2; ++side) {
      const size_t t = side == 0 ? m - 1 : m, other = side == 0 ? m : m - 1;
      const int pos = teeth[t].fdi % 10;
      if (pos == 1 || teeth[other].fdi % 10 != 1) continue;
      if (!upper) {  // lower centrals are as wide as the laterals: no size to go by
        first[side] = 1;
        continue;
      }
      double ref = 0;  // mean area of the 3s and 4s
      int count = 0;
      for (const GrownTooth& g : teeth)
        if (g.fdi % 10 == 3 || g.fdi % 10 == 4) ref += g.area, ++count;
      if (count == 0 || a(other) > o.central_oversize * ref / count) continue;
      const double ratio = a(t) / a(other);
      if (ratio >= o.central_ratio && ratio <= 1 / o.central_ratio)
        first[side] = 1;
      else if (ratio < o.lateral_ratio && pos > 2)
        first[side] = 2;
    }
  }
  if (first[0] == 0 && first[1] == 0) return false;
  const Vec3 mid = 0.5 * (teeth[k - 1].centroid + teeth[k].centroid);
  std::map<int, int> to;
  for (size_t side = 0; side < 2; ++side) {
    if (first[side] == 0) continue;
    std::vector<size_t> idx;  // from the midline outwards
    if (side == 0)
      for (size_t i = k; i-- > 0;) idx.push_back(i);
    else
      for (size_t i = k; i < n; ++i) idx.push_back(i);
    // The side's quadrant: the first tooth's along the arch for [0, k), the last one's for [k, n).
    const int q = side == 0 ? q_lo : teeth[n - 1].fdi / 10;
    std::vector<Vec3> centroids;
    for (const size_t i : idx) centroids.push_back(teeth[i].centroid);
    const std::vector<int> pos =
        number_side_by_spacing(centroids, mid, found.curve.frame.occlusal, found.jaw,
                               {.skip_cost = o.renumber_skip_cost, .first_position = first[side]});
    if (pos.empty()) return false;
    for (size_t j = 0; j < idx.size(); ++j) to[teeth[idx[j]].fdi] = q * 10 + pos[j];
  }
  return relabelled(seg, to);
}

// Both first premolars extracted and their spaces closed (AutomaticOptions::renumber_extractions): when
// on both sides of the arch the tooth numbered 5 is a molar by its area (at least extraction_molar_share
// of the 3's and of the 4's), every tooth from the 4 on is numbered one on (the 4 is the second premolar,
// the 5 the first molar). Returns whether any number changed.
bool renumbered_for_extractions(ToothSegmenter& seg, std::span<const double> area, const AutoSeeds& found,
                                const AutomaticOptions& o) {
  if (found.jaw != Jaw::kUpper && found.jaw != Jaw::kLower) return false;
  const std::map<int, double> region = tooth_areas(seg, area);
  const std::array<int, 2> quadrants = found.jaw == Jaw::kUpper ? std::array{1, 2} : std::array{4, 3};
  for (const int q : quadrants) {
    const auto at = [&](int p) {
      const auto it = region.find(10 * q + p);
      return it == region.end() ? 0.0 : it->second;
    };
    if (at(3) <= 0 || at(4) <= 0 || at(8) > 0 || at(5) < o.extraction_molar_share * std::max(at(3), at(4)))
      return false;
  }
  // From the back so that a new number never collides with an old one.
  for (const int q : quadrants)
    for (int p = 7; p >= 4; --p)
      if (region.count(10 * q + p)) seg.relabel(10 * q + p, 10 * q + p + 1);
  return true;
}

// A lower front crown grown as one region over two crowns (AutomaticOptions::split_double_front_crowns):
// the seeds with it cut in two and the arch numbered again by its spacing, or empty when there is none.
std::vector<ToothSeed> split_double_front_crown(const ToothSegmenter& seg, const AutoSeeds& found,
                                                std::span<const double> area, const AutomaticOptions& o) {
  const Mesh& mesh = seg.mesh();
  const std::vector<int>& labels = seg.labels();
  const std::vector<GrownTooth> teeth = grown_teeth(seg, area, found);
  // The arch must run from one quadrant to the other: [0, m) in the first teeth's quadrant, [m, n) in the
  // other's.
  const size_t n = teeth.size();
  if (n < 4) return {};
  const int q_lo = teeth.front().fdi / 10, q_hi = teeth.back().fdi / 10;
  size_t m = 0;
  while (m < n && teeth[m].fdi / 10 == q_lo) ++m;
  for (size_t i = m; i < n; ++i)
    if (teeth[i].fdi / 10 == q_lo) return {};
  if (m < 1 || m >= n || q_lo == q_hi) return {};
  // The front tooth with the largest area against the larger of its two neighbours, when over the share
  // (and, in an upper jaw, wide enough along the arch for two crowns).
  const bool upper = found.jaw == Jaw::kUpper;
  auto extent = [&](int fdi) {
    std::vector<double> sv, wv;
    for (size_t v = 0; v < labels.size(); ++v)
      if (labels[v] == fdi) sv.push_back(found.curve.locate(mesh.positions[v]).first), wv.push_back(area[v]);
    return quantile_extent(sv, wv, 0.05, 0.95);
  };
  size_t best = n;
  double best_ratio = o.double_crown_share;
  for (size_t i = 1; i + 1 < n; ++i) {
    const int p = teeth[i].fdi % 10;
    if (p < 1 || p > (upper ? 5 : 3)) continue;
    const double ratio = teeth[i].area / std::max(teeth[i - 1].area, teeth[i + 1].area);
    if (ratio < best_ratio) continue;
    if (upper && extent(teeth[i].fdi) < o.double_crown_width_share * mean_crown_width(teeth[i].fdi)) continue;
    best_ratio = ratio, best = i;
  }
  if (best == n) return {};
  // Cut at its area's median arch position.
  const int fdi = teeth[best].fdi;
  std::vector<std::pair<double, int>> order;
  double total = 0;
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] == fdi) {
      order.emplace_back(found.curve.locate(mesh.positions[v]).first, static_cast<int>(v));
      total += area[v];
    }
  if (order.empty()) return {};
  std::sort(order.begin(), order.end());
  double acc = 0, cut = order[0].first;
  for (const auto& [sv, v] : order) {
    acc += area[static_cast<size_t>(v)];
    if (acc >= 0.5 * total) {
      cut = sv;
      break;
    }
  }
  std::array<Vec3, 2> c{Vec3::Zero(), Vec3::Zero()};  // the halves below and above the cut
  std::array<double, 2> a{0, 0};
  std::vector<int> part(labels.size(), 0);
  for (const auto& [sv, v] : order) {
    const auto u = static_cast<size_t>(v);
    const size_t h = sv < cut ? 0 : 1;
    c[h] += area[u] * mesh.positions[u], a[h] += area[u];
    part[u] = static_cast<int>(h) + 1;
  }
  if (a[0] <= 0 || a[1] <= 0) return {};
  // The arch with the halves for the tooth, ordered along the curve; index n + 2 stands for the new ones.
  std::vector<Vec3> centroid;
  std::vector<size_t> source;  // index into teeth, or n + h for half h
  for (size_t i = 0; i < n; ++i) {
    if (i != best) {
      centroid.push_back(teeth[i].centroid), source.push_back(i);
      continue;
    }
    for (size_t h = 0; h < 2; ++h) centroid.push_back(c[h] / a[h]), source.push_back(n + h);
  }
  // Where the midline may lie: where it is (both halves on the tooth's side), or between the halves when
  // the tooth is a central incisor next to it and the other side starts with a central too (one of the
  // two is then a lateral). Only the sides with a half are numbered again, and a side's tooth next to the
  // midline keeps its position, so a side the partition numbered from a lateral (a central missing) stays
  // so; a half next to the midline takes the region's position, or (the midline where it is) the one
  // before it: the partition numbered the region from its centre, which lies between the two crowns.
  // Of these, the numbering whose sides fit the spacing best is taken.
  const int p_best = fdi % 10;
  std::vector<std::pair<size_t, int>> choices{{best < m ? m + 1 : m, p_best}};  // (bound, a half's first)
  if ((best + 1 == m || best == m) && p_best > 1) choices.emplace_back(best < m ? m + 1 : m, p_best - 1);
  const size_t other_first = best < m ? m : m - 1;  // the other side's tooth next to the midline
  if ((best + 1 == m || best == m) && p_best == 1 && teeth[other_first].fdi % 10 == 1)
    choices.emplace_back(best + 1, 1);
  double best_cost = std::numeric_limits<double>::infinity();
  std::map<size_t, int> number;  // index into `centroid` -> FDI
  for (const auto& [b, half_first] : choices) {
    double cost = 0;
    std::map<size_t, int> to;
    const Vec3 mid = 0.5 * (centroid[b - 1] + centroid[b]);
    for (size_t side = 0; side < 2; ++side) {
      std::vector<size_t> idx;  // from the midline outwards
      if (side == 0)
        for (size_t i = b; i-- > 0;) idx.push_back(i);
      else
        for (size_t i = b; i < centroid.size(); ++i) idx.push_back(i);
      if (idx.empty()) continue;
      std::vector<Vec3> pts;
      for (const size_t i : idx) pts.push_back(centroid[i]);
      const size_t inner = source[idx.front()];
      const int first = inner < n ? teeth[inner].fdi % 10 : half_first;
      const SpacingNumbering fit =
          fit_side_by_spacing(pts, mid, found.curve.frame.occlusal, found.jaw,
                              {.skip_cost = o.renumber_skip_cost, .first_position = first});
      cost += fit.cost;  // every side's fit counts, the sides kept as they are too
      bool halved = false;
      for (const size_t i : idx) halved = halved || source[i] >= n;
      for (size_t j = 0; j < idx.size(); ++j)
        to[idx[j]] = !halved                    ? teeth[source[idx[j]]].fdi
                     : j < fit.positions.size() ? (side == 0 ? q_lo : q_hi) * 10 + fit.positions[j]
                                                : 0;
    }
    if (cost < best_cost) best_cost = cost, number = std::move(to);
  }
  if (!std::isfinite(best_cost)) return {};
  std::map<int, int> renumbered;  // old FDI -> new FDI of the other teeth
  for (const auto& [i, f] : number)
    if (source[i] < n) renumbered[teeth[source[i]].fdi] = f;
  std::set<int> given;
  for (const auto& [i, f] : number) given.insert(f);
  std::vector<ToothSeed> seeds;
  for (ToothSeed t : seg.seeds()) {
    if (t.fdi == fdi) continue;
    if (const auto it = renumbered.find(t.fdi); it != renumbered.end())
      t.fdi = it->second;
    else if (given.count(t.fdi))
      continue;  // a seed without a region whose number now belongs to a tooth
    seeds.push_back(t);
  }
  // Each half is seeded at its most central vertex (seeds_from_labels.hpp).
  for (const auto& cv : central_vertices(mesh, seg.topology(), part))
    for (const auto& [i, f] : number)
      if (source[i] == n + static_cast<size_t>(cv.label - 1)) seeds.push_back({cv.vertex, f});
  return seeds;
}

// One premolar missing on both sides, numbered as the first on one side and the second on the other
// (AutomaticOptions::match_extraction_sides): the side's 4 is numbered 5. Returns whether it changed.
bool renumbered_extraction_sides(ToothSegmenter& seg, std::span<const double> area, const AutoSeeds& found) {
  if (found.jaw != Jaw::kUpper && found.jaw != Jaw::kLower) return false;
  const std::map<int, double> region = tooth_areas(seg, area);
  const std::array<int, 2> quadrants = found.jaw == Jaw::kUpper ? std::array{1, 2} : std::array{4, 3};
  std::array<int, 2> single{0, 0};  // the one premolar's position on each side (0: not one)
  for (size_t i = 0; i < 2; ++i) {
    const auto has = [&](int p) { return region.count(10 * quadrants[i] + p) > 0; };
    if (has(3) && has(6) && has(4) != has(5)) single[i] = has(4) ? 4 : 5;
  }
  if (single[0] == 0 || single[1] == 0 || single[0] == single[1]) return false;
  const int q = quadrants[single[0] == 4 ? 0 : 1];
  seg.relabel(10 * q + 4, 10 * q + 5);
  return true;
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
  std::map<int, int> to;
  for (size_t i = 0; i < ids.size(); ++i) to[ids[i]] = num.fdi[i];
  relabelled(seg, to);
  return num.jaw;
}

namespace {

// The automatic mode from `found`, find_tooth_seeds' result for options.jaw (kUnknown: detected).
AutomaticResult run_automatic(ToothSegmenter& seg, std::span<const double> area,
                              const AutomaticOptions& options, const AutoSeeds& found) {
  AutomaticResult out;
  out.frame = found.frame;
  out.jaw = found.jaw;
  std::vector<ToothSeed> seeds;
  for (const auto& t : found.teeth)
    for (int v : t.seeds) seeds.push_back({v, t.fdi});
  if (options.reseed_at_centres)
    seg.set_seeds_with_coarse_cut(seeds);  // the first pass sizes the second's seeds (seg12a)
  else
    seg.set_uncentred_seeds(seeds);
  if (options.reseed_at_centres) {
    std::vector<ToothSeed> centred = centred_seeds(seg, found, options);
    if (options.add_unclaimed_pieces)
      for (const ToothSeed& t : unclaimed_teeth(seg, found, area, options)) centred.push_back(t);
    if (options.add_end_molars)
      for (const ToothSeed& t : end_molars(seg, found, area, options)) centred.push_back(t);
    const std::vector<int> first = seg.labels();
    const double first_free = seg.options().growing.tooth_free_radius;  // the first pass's free radius
    if (!centred.empty()) seg.set_centred_seeds(centred);
    if (options.leak_share > 0 && !centred.empty()) {
      // A tooth that took much of the first pass's gingiva has most likely flooded it through a weak
      // groove from its new seed: it grows from its first-pass seeds again, with their free radius.
      std::map<int, std::pair<int, int>> count;  // FDI -> (vertices, of which first-pass gingiva)
      for (size_t v = 0; v < first.size(); ++v)
        if (seg.labels()[v] > 0) {
          auto& c = count[seg.labels()[v]];
          ++c.first;
          if (first[v] == 0) ++c.second;
        }
      std::vector<ToothSeed> next;
      bool reverted = false;
      for (const ToothSeed& c : centred) {
        const auto it = count.find(c.fdi);
        const bool leak = it != count.end() && it->second.second > options.leak_share * it->second.first;
        bool back = false;
        for (const ToothSeed& f : seeds)
          if (leak && f.fdi == c.fdi) next.push_back({f.vertex, f.fdi, first_free}), back = true;
        if (!back) next.push_back(c);
        reverted = reverted || back;
      }
      if (reverted) seg.set_centred_seeds(std::move(next));
    }
    if (options.regain_seeded_parts && !centred.empty()) {
      std::vector<ToothSeed> regained = with_regained_parts(seg, found, area, seeds, first_free, options);
      if (!regained.empty()) seg.set_centred_seeds(std::move(regained));
    }
  }
  if (options.reseed_at_centres && options.merge_split_crowns) {
    std::vector<ToothSeed> merged = merged_split_crowns(seg, found, area, options, SplitCrownPairs::kClose);
    if (!merged.empty()) seg.set_centred_seeds(std::move(merged));
  }
  if (options.reseed_at_centres && options.split_wide_incisors && found.jaw == Jaw::kLower) {
    std::vector<ToothSeed> split = split_wide_incisors(seg, found, area, options);
    if (!split.empty()) seg.set_centred_seeds(std::move(split));
  }
  if (options.reseed_at_centres) {
    std::vector<ToothSeed> kept = without_non_crowns(seg, area, options);
    if (!kept.empty()) seg.set_centred_seeds(std::move(kept));
  }
  if (options.reseed_at_centres && options.drop_gum_fragments)
    dropped_gum_fragments(seg, area, found, options);
  if (options.reseed_at_centres && (options.number_centrals_by_area || options.midline_by_first_molars))
    renumbered_by_central_areas(seg, area, found, options);
  if (options.reseed_at_centres && options.renumber_extractions)
    renumbered_for_extractions(seg, area, found, options);
  if (options.reseed_at_centres && options.match_extraction_sides)
    renumbered_extraction_sides(seg, area, found);
  out.teeth = static_cast<int>(found.teeth.size());
  return out;
}

// The central pair's share (AutomaticOptions::jaw_centrals_weight): the smaller area of the two teeth
// next to the midline over the larger of their outer neighbours', the teeth ordered by their numbers
// along the arch (quadrants 1 and 2, or 4 and 3). NaN with fewer than two teeth on a side.
double central_pair_share(const ToothSegmenter& seg, std::span<const double> area, Jaw jaw) {
  const std::map<int, double> region = tooth_areas(seg, area);
  const int q_right = jaw == Jaw::kLower ? 4 : 1, q_left = jaw == Jaw::kLower ? 3 : 2;
  std::vector<double> right, left;  // from the midline outwards
  for (const auto& [fdi, a] : region) {
    if (fdi / 10 == q_right) right.push_back(a);
    if (fdi / 10 == q_left) left.push_back(a);
  }
  if (right.size() < 2 || left.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  return std::min(right[0], left[0]) / std::max(right[1], left[1]);
}

// The final flood (AutomaticOptions::final_central_flood): every tooth grown again from its seeds and one
// more at its region's central vertex, its number kept; a tooth whose region runs off its grooves
// (final_flood_groove_share) keeps its seeds before it, and where a tooth is lost or its region falls under
// final_flood_min_share of its area before it, the seeds before it are set again.
void reflooded_from_centres(ToothSegmenter& seg, std::span<const double> area, const AutomaticOptions& o) {
  const std::vector<int> labels_before = seg.labels();
  const std::map<int, double> before = tooth_areas(seg, area);
  if (before.empty()) return;
  const SegmentationOptions& so = seg.options();
  const std::vector<double> to_gum = distance_to_gingiva(seg.mesh(), seg.topology(), seg.labels());
  std::vector<ToothSeed> seeds;
  for (const LabelledSeed& c : central_vertices(seg.mesh(), seg.topology(), seg.labels())) {
    // The free radius of a seed at a crown's centre (ToothSegmenter::set_centred_seeds: at most half the
    // type's width + free_radius_margin) and, as in the second pass, within its region's distance to the
    // gingiva less gum_clearance: the disk, which ignores every barrier, stays on what the region held.
    // It is the seed's own: the seeds stay automatic ones (no crown shape when a case replays them).
    const double capped = crown_free_radius(c.label, so.centred_seed_free_radius, so.free_radius_margin);
    const double free = capped < 0 ? so.centred_seed_free_radius : capped;
    const double near_gum =
        gum_free_radius(to_gum, c.vertex, std::min(free, front_free_radius(c.label, o)), o);
    seeds.push_back({c.vertex, c.label, near_gum < 0 ? free : near_gum});
  }
  const std::vector<ToothSeed> previous = seg.seeds();
  auto with_previous = [&](std::vector<ToothSeed> centred) {
    centred.insert(centred.end(), previous.begin(), previous.end());
    return centred;
  };
  seg.set_centred_seeds(with_previous(seeds));
  if (o.final_flood_groove_share > 0) {
    const std::vector<int> leaked = teeth_off_their_grooves(seg.topology(), labels_before, seg.labels(),
                                                            seg.feature_region(), o.final_flood_groove_share);
    if (!leaked.empty()) {
      std::erase_if(seeds,
                    [&](const ToothSeed& s) { return std::ranges::find(leaked, s.fdi) != leaked.end(); });
      seg.set_centred_seeds(with_previous(std::move(seeds)));
    }
  }
  const std::map<int, double> after = tooth_areas(seg, area);
  bool kept = after.size() == before.size();
  for (const auto& [fdi, a] : before) {
    const auto it = after.find(fdi);
    kept = kept && it != after.end() && it->second >= o.final_flood_min_share * a;
  }
  if (!kept) seg.set_centred_seeds(previous);
}

// AutomaticOptions::reseed_as_clicked, clicked_end_molars_uncapped and clicked_keep_share.
void reseeded_as_clicked(ToothSegmenter& seg, const AutomaticOptions& o) {
  const std::vector<double> to_gum = distance_to_gingiva(seg.mesh(), seg.topology(), seg.labels());
  std::vector<ToothSeed> seeds;
  for (const LabelledSeed& c : central_vertices(seg.mesh(), seg.topology(), seg.labels())) {
    if (!is_valid_fdi(c.label)) continue;  // a tooth not numbered keeps no seed of a user's
    const double cap = gum_free_radius(to_gum, c.vertex, std::numeric_limits<double>::infinity(), o);
    seeds.push_back({.vertex = c.vertex, .fdi = c.label, .free_cap = cap});
  }
  if (seeds.empty()) return;
  if (o.clicked_end_molars_uncapped) {
    std::map<int, int> last;  // quadrant -> the highest position numbered in it
    for (const ToothSeed& s : seeds) last[s.fdi / 10] = std::max(last[s.fdi / 10], s.fdi % 10);
    for (ToothSeed& s : seeds)
      if (s.fdi % 10 >= 6 && s.fdi % 10 == last[s.fdi / 10]) s.free_cap = -1;
  }
  const std::vector<int> before = seg.labels();
  const std::vector<ToothSeed> previous = seg.seeds();
  seg.set_clicked_seeds(seeds);
  if (o.clicked_keep_share <= 0) return;
  const ShrunkTeeth shrunk = teeth_shrunk_by_a_flood(before, seg.labels(), o.clicked_keep_share);
  if (shrunk.to_gum.empty() && shrunk.to_teeth.empty()) return;
  auto among = [](const std::vector<int>& teeth, int fdi) {
    return std::ranges::find(teeth, fdi) != teeth.end();
  };
  std::vector<ToothSeed> again;
  for (ToothSeed s : seeds) {
    if (among(shrunk.to_gum, s.fdi)) continue;  // its seeds before the pass instead
    if (among(shrunk.to_teeth, s.fdi)) {
      // An automatic seed (a free radius of its own): it floods without its type's crown shape.
      s.free_radius = s.free_cap >= 0 ? s.free_cap : seg.options().growing.tooth_free_radius;
      s.free_cap = -1;
    }
    again.push_back(s);
  }
  for (const ToothSeed& s : previous)
    if (among(shrunk.to_gum, s.fdi)) again.push_back(s);
  seg.set_seeds(std::move(again));
}

}  // namespace

AutomaticResult segment_automatically(ToothSegmenter& seg, const AutomaticOptions& options) {
  const std::vector<double> area = vertex_areas(seg.mesh());  // mm², shared by the rules
  const AutoSeeds found =
      find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature(), options.seeding, options.jaw);
  // The rules that need the jaw decided, once it is (the jaw check below reads the central incisors' areas).
  auto finished = [&](const AutomaticResult& out, const AutoSeeds& used) {
    if (options.reseed_at_centres && options.split_double_front_crowns &&
        (out.jaw == Jaw::kLower || (out.jaw == Jaw::kUpper && options.double_crown_width_share > 0))) {
      std::vector<ToothSeed> split = split_double_front_crown(seg, used, area, options);
      if (!split.empty()) seg.set_centred_seeds(std::move(split));
    }
    if (options.reseed_at_centres && options.drop_gum_ends) dropped_gum_ends(seg, area, used, options);
    if (options.reseed_at_centres && options.split_arch_share > 0) {
      std::vector<ToothSeed> merged =
          merged_split_crowns(seg, used, area, options, SplitCrownPairs::kAlongArch);
      if (!merged.empty()) seg.set_centred_seeds(std::move(merged));
    }
    if (options.reseed_at_centres && options.close_unspaced_gaps)
      renumbered_unspaced_gaps(seg, area, used, options);
    if (options.reseed_at_centres && options.final_central_flood) reflooded_from_centres(seg, area, options);
    if (options.reseed_at_centres && options.reseed_as_clicked) reseeded_as_clicked(seg, options);
    return out;
  };
  AutomaticResult out = run_automatic(seg, area, options, found);
  if (options.jaw != Jaw::kUnknown || options.jaw_centrals_weight <= 0 || !options.reseed_at_centres)
    return finished(out, found);
  // The jaw once more, with the grown teeth: upper centrals are the largest front crowns, lower ones the
  // smallest. When the cue overturns the jaw, the arch is segmented again for the other jaw.
  const double share = central_pair_share(seg, area, out.jaw);
  const double score = found.jaw_score + options.jaw_centrals_weight * (share - options.jaw_centrals_share);
  if (!std::isfinite(score) || (score > 0) == (out.jaw == Jaw::kUpper)) return finished(out, found);
  AutomaticOptions flipped = options;
  flipped.jaw = out.jaw == Jaw::kUpper ? Jaw::kLower : Jaw::kUpper;
  // The seeds for the other jaw come from the partition the first run made for it: the arch frame, the
  // crown pieces and the passes between them do not depend on the jaw (what the segmenter holds, topology,
  // curvature, feature region and its thinning, neither).
  const AutoSeeds other = found.other_jaw ? found.other_jaw()
                                          : find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature(),
                                                             options.seeding, flipped.jaw);
  return finished(run_automatic(seg, area, flipped, other), other);
}

}  // namespace orthoset
