#include "orthoset/segmentation/arch_partition.hpp"

#include "orthoset/segmentation/crown_widths.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace orthoset {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One piece or a part of one, on one side of the midline, in distance from the midline (mm).
struct Item {
  int piece = -1;
  double s_lo = -1e300, s_hi = 1e300;  // the part of the piece (signed arch position)
  double centre = 0, lo = 0, hi = 0, area = 0;
  double discard = 0;
  std::vector<double> d;       // distances of its vertices from the midline, ascending
  std::vector<double> cum_a;   // prefix sums of their areas (size d + 1)
  std::vector<double> cum_ad;  // prefix sums of area * distance
};

struct Stats {
  double centre = 0, width = 0, gap = 0;
  double groove = 0;  // cost of the grooves the tooth spans and of the shallow passes it is cut from
};

/// Groove depths between pieces (PieceGroove), NaN where none is known.
struct GrooveTable {
  size_t pieces = 0;
  std::vector<double> depth;
  double at(int a, int b) const {
    if (a < 0 || b < 0 || a == b || depth.empty()) return std::numeric_limits<double>::quiet_NaN();
    return depth[static_cast<size_t>(a) * pieces + static_cast<size_t>(b)];
  }
};

struct Step {
  int from_i = -1, from_p = -1;
  int kind = 0;  // 0 discard, 1 group, 2 split
  int parts = 1;
};

struct SideResult {
  double cost = kInf;
  std::vector<PartitionTooth> teeth;  // centres in distance from the midline, converted by the caller
};

constexpr int kMaxSplit = 8;

/// Builds an item from the vertices of piece `pc` with arch position in [s_lo, s_hi); its extent [lo, hi]
/// leaves out `trim` of its area at either end.
Item make_item(const ArchPiece& pc, int piece, double s_lo, double s_hi, double m, double sign, double trim) {
  Item it;
  it.piece = piece, it.s_lo = s_lo, it.s_hi = s_hi;
  std::vector<std::pair<double, double>> da;
  for (size_t v = 0; v < pc.s.size(); ++v)
    if (pc.s[v] >= s_lo && pc.s[v] < s_hi) da.emplace_back(sign * (pc.s[v] - m), pc.area[v]);
  std::sort(da.begin(), da.end());
  it.d.reserve(da.size());
  it.cum_a.assign(1, 0.0);
  it.cum_ad.assign(1, 0.0);
  for (const auto& [d, a] : da) {
    it.d.push_back(d);
    it.cum_a.push_back(it.cum_a.back() + a);
    it.cum_ad.push_back(it.cum_ad.back() + a * d);
  }
  it.area = it.cum_a.back();
  it.centre = it.area > 0 ? it.cum_ad.back() / it.area : 0;
  it.lo = it.hi = 0;
  if (!da.empty()) {
    size_t b = 0, e = it.d.size() - 1;
    while (b < e && it.cum_a[b + 1] < trim * it.area) ++b;
    while (e > b && it.cum_a[e] > (1 - trim) * it.area) --e;
    it.lo = it.d[b], it.hi = it.d[e];
  }
  return it;
}

/// Stats of the item's vertices with distance in [d0, d1).
Stats range_stats(const Item& it, double d0, double d1) {
  const auto b = static_cast<size_t>(std::lower_bound(it.d.begin(), it.d.end(), d0) - it.d.begin());
  const auto e = static_cast<size_t>(std::lower_bound(it.d.begin(), it.d.end(), d1) - it.d.begin());
  if (e <= b) return {0.5 * (d0 + d1), d1 - d0, 0};
  const double a = it.cum_a[e] - it.cum_a[b];
  const double c = a > 0 ? (it.cum_ad[e] - it.cum_ad[b]) / a : 0.5 * (d0 + d1);
  return {c, it.d[e - 1] - it.d[b], 0};
}

/// Cut distances of item `it` into t teeth at positions q..q+t-1 (0-based), in proportion to W.
std::array<double, kMaxSplit + 1> cut_points(const Item& it, int q, int t, const std::array<double, 8>& W) {
  std::array<double, kMaxSplit + 1> cut{};
  double total = 0;
  for (int u = 0; u < t; ++u) total += W[static_cast<size_t>(q + u)];
  cut[0] = it.lo;
  for (int u = 0; u < t; ++u)
    cut[static_cast<size_t>(u + 1)] =
        cut[static_cast<size_t>(u)] + (it.hi - it.lo) * W[static_cast<size_t>(q + u)] / total;
  cut[0] = -kInf, cut[static_cast<size_t>(t)] = kInf;
  return cut;
}

/// The side's best partition over scales k = k0, k0 + step, .. <= k1; `per_k` (when given) receives the
/// best cost at each scale. `closed` (1..8, 0 = none) is a position whose tooth is missing with its space
/// closed: no tooth takes it and the teeth behind it move towards the midline by its width.
SideResult solve_side(const std::vector<Item>& items, double m, double sign, const std::array<double, 8>& W,
                      const PartitionOptions& o, const GrooveTable& grooves, double k0, double k1,
                      std::vector<double>* per_k, int closed = 0) {
  const size_t n = items.size();
  std::array<double, 8> c{};
  double acc = 0;
  for (size_t p = 0; p < 8; ++p) {
    c[p] = acc + W[p] / 2, acc += W[p];
    if (static_cast<int>(p) + 1 == closed) acc -= W[p];
  }
  const int G = std::clamp(o.max_group, 1, 16);
  // Group statistics for items [i, j).
  std::vector<std::vector<Stats>> gs(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j <= std::min(n, i + static_cast<size_t>(G)); ++j) {
      std::array<std::pair<double, double>, 16> iv{};
      const size_t cnt = j - i;
      double a = 0, ce = 0;
      for (size_t t = i; t < j; ++t) {
        iv[t - i] = {items[t].lo, items[t].hi};
        a += items[t].area, ce += items[t].area * items[t].centre;
      }
      std::sort(iv.begin(), iv.begin() + static_cast<long>(cnt));
      double run = iv[0].second, gap = 0;
      for (size_t t = 1; t < cnt; ++t) {
        gap += std::max(0.0, iv[t].first - run);
        run = std::max(run, iv[t].second);
      }
      gs[i].push_back({a > 0 ? ce / a : items[i].centre, run - iv[0].first, gap, 0.0});
    }
  }
  // Grooves: a tooth over pieces parted by a deep groove, or cut off from pieces it meets at a shallow
  // pass (the items just before it, within one group's reach), pays for it.
  auto cut_from_previous = [&](size_t i, size_t j) {
    double cost = 0;
    for (size_t a = i >= static_cast<size_t>(G) ? i - static_cast<size_t>(G) : 0; a < i; ++a)
      for (size_t b = i; b < j; ++b) {
        const double d = grooves.at(items[a].piece, items[b].piece);
        if (std::isfinite(d)) cost += o.groove_cut_weight * std::max(0.0, o.groove_shallow - d);
      }
    return cost;
  };
  std::vector<double> split_groove(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    double inside = 0;
    for (size_t g = 0; g < gs[i].size(); ++g) {
      for (size_t a = i; a < i + g; ++a) {
        const double d = grooves.at(items[a].piece, items[i + g].piece);
        if (std::isfinite(d)) inside += o.groove_weight * std::max(0.0, d - o.groove_deep);
      }
      gs[i][g].groove += inside + cut_from_previous(i, i + g + 1);
    }
    split_groove[i] = cut_from_previous(i, i + 1);
  }
  // Split statistics: item i cut into t = 2..8 teeth at positions q.. (0-based), sub-part u.
  auto split_index = [](size_t i, int t, int q, int u) {
    return ((i * (kMaxSplit - 1) + static_cast<size_t>(t - 2)) * 8 + static_cast<size_t>(q)) * kMaxSplit +
           static_cast<size_t>(u);
  };
  std::vector<Stats> split(n * (kMaxSplit - 1) * 8 * kMaxSplit);
  for (size_t i = 0; i < n; ++i)
    for (int t = 2; t <= kMaxSplit; ++t)
      for (int q = 0; q + t <= 8; ++q) {
        const auto cut = cut_points(items[i], q, t, W);
        for (int u = 0; u < t; ++u)
          split[split_index(i, t, q, u)] =
              range_stats(items[i], cut[static_cast<size_t>(u)], cut[static_cast<size_t>(u + 1)]);
      }
  // Highest extent of the (substantial) items before i: a tooth starting at i that reaches back below it
  // overlaps its neighbour along the arch, which crowns of two teeth rarely do.
  std::vector<double> prev_hi(n + 1, -kInf);
  for (size_t i = 0; i < n; ++i)
    prev_hi[i + 1] = std::max(prev_hi[i], items[i].area >= o.overlap_min_area ? items[i].hi : -kInf);
  SideResult best;
  std::vector<std::array<double, 9>> dp(n + 1);
  std::vector<std::array<Step, 9>> from(n + 1);
  std::vector<std::array<Step, 9>> best_from;
  int best_p = 0;
  if (per_k) per_k->clear();
  for (double k = k0; k <= k1 + 1e-9; k += o.scale_step) {
    auto tooth = [&](const Stats& s, size_t q) {
      const double dw = std::abs(s.width + o.erosion - k * W[q]);
      return std::abs(s.centre - k * c[q]) + o.width_weight * dw +
             o.type_weight * std::max(0.0, dw - o.type_tolerance) + o.gap_weight * s.gap + s.groove;
    };
    for (auto& row : dp) row.fill(kInf);
    dp[0][0] = 0;
    for (size_t i = 0; i < n; ++i)
      for (int p = 0; p <= 8; ++p) {
        const double base = dp[i][static_cast<size_t>(p)];
        if (!std::isfinite(base)) continue;
        auto relax = [&](size_t j, int q, double cost, Step st) {
          if (cost < dp[j][static_cast<size_t>(q)])
            dp[j][static_cast<size_t>(q)] = cost, from[j][static_cast<size_t>(q)] = st;
        };
        relax(i + 1, p, base + items[i].discard, {static_cast<int>(i), p, 0, 1});
        double group_lo = kInf;
        for (size_t g = 0; g < gs[i].size(); ++g) {
          const Stats& s = gs[i][g];
          if (s.width > o.max_tooth_width) break;
          group_lo = std::min(group_lo, items[i + g].lo);
          const double overlap = p > 0 ? o.overlap_weight * std::max(0.0, prev_hi[i] - group_lo) : 0.0;
          for (int q = p + 1; q <= 8; ++q)
            if (q != closed)
              relax(i + 1 + g, q,
                    base + tooth(s, static_cast<size_t>(q - 1)) + o.skip_cost * (q - p - 1) + overlap,
                    {static_cast<int>(i), p, 1, 1});
        }
        for (int t = 2; t <= kMaxSplit; ++t)
          for (int q = p + 1; q + t - 1 <= 8; ++q) {
            if (closed >= q && closed <= q + t - 1) continue;
            double cost = base + o.split_cost * (t - 1) + o.skip_cost * (q - p - 1) + split_groove[i];
            for (int u = 0; u < t; ++u)
              cost += tooth(split[split_index(i, t, q - 1, u)], static_cast<size_t>(q - 1 + u));
            relax(i + 1, q + t - 1, cost, {static_cast<int>(i), p, 2, t});
          }
      }
    int bp = 0;
    for (int p = 1; p <= 8; ++p)
      if (dp[n][static_cast<size_t>(p)] < dp[n][static_cast<size_t>(bp)]) bp = p;
    if (per_k) per_k->push_back(dp[n][static_cast<size_t>(bp)]);
    if (dp[n][static_cast<size_t>(bp)] < best.cost) {
      best.cost = dp[n][static_cast<size_t>(bp)];
      best_from = from;
      best_p = bp;
    }
  }
  if (!std::isfinite(best.cost) || per_k) return best;
  size_t i = n;
  int p = best_p;
  while (i > 0) {
    const Step st = best_from[i][static_cast<size_t>(p)];
    const size_t i0 = static_cast<size_t>(st.from_i);
    if (st.kind == 1) {
      PartitionTooth t;
      t.fdi = p;  // position for now
      for (size_t u = i0; u < i; ++u) t.parts.push_back({items[u].piece, items[u].s_lo, items[u].s_hi});
      const Stats& s = gs[i0][i - i0 - 1];
      t.centre = s.centre, t.width = s.width;
      best.teeth.push_back(std::move(t));
    } else if (st.kind == 2) {
      const Item& it = items[i0];
      const int q = p - st.parts + 1;
      const auto cut = cut_points(it, q - 1, st.parts, W);
      for (int u = 0; u < st.parts; ++u) {
        // Distances [cut_u, cut_u+1) back to signed arch positions, within the item's own range.
        double a = m + sign * cut[static_cast<size_t>(u)], b = m + sign * cut[static_cast<size_t>(u + 1)];
        if (a > b) std::swap(a, b);
        PartitionTooth t;
        t.fdi = q + u;
        t.parts.push_back({it.piece, std::max(a, it.s_lo), std::min(b, it.s_hi)});
        const Stats& s = split[split_index(i0, st.parts, q - 1, u)];
        t.centre = s.centre, t.width = s.width;
        best.teeth.push_back(std::move(t));
      }
    }
    i = i0;
    p = st.from_p;
  }
  return best;
}

}  // namespace

ArchPartition partition_arch(const std::vector<ArchPiece>& pieces, Jaw jaw, const PartitionOptions& o,
                             const std::vector<PieceGroove>& grooves) {
  const bool upper = jaw != Jaw::kLower;
  const CrownWidths& W = o.neutral_widths ? neutral_crown_widths() : mean_crown_widths(jaw);
  const int quad_pos = upper ? 2 : 4, quad_neg = upper ? 1 : 3;
  ArchPartition best;
  best.cost = kInf;
  if (pieces.empty()) {
    best.cost = 0;
    return best;
  }
  GrooveTable table;
  if (!grooves.empty()) {
    table.pieces = pieces.size();
    table.depth.assign(table.pieces * table.pieces, std::numeric_limits<double>::quiet_NaN());
    for (const PieceGroove& g : grooves) {
      if (g.a < 0 || g.b < 0 || static_cast<size_t>(g.a) >= table.pieces ||
          static_cast<size_t>(g.b) >= table.pieces || !std::isfinite(g.depth))
        continue;
      table.depth[static_cast<size_t>(g.a) * table.pieces + static_cast<size_t>(g.b)] = g.depth;
      table.depth[static_cast<size_t>(g.b) * table.pieces + static_cast<size_t>(g.a)] = g.depth;
    }
  }
  const double mstep = std::max(o.midline_step, 1e-3);
  std::vector<double> priors{0.0};
  for (double p : o.midline_priors) priors.push_back(p);
  double mlo = 0, mhi = 0;
  for (double p : priors) mlo = std::min(mlo, p), mhi = std::max(mhi, p);
  const int ilo = static_cast<int>(std::floor((mlo - o.midline_range) / mstep + 1e-9));
  const int ihi = static_cast<int>(std::ceil((mhi + o.midline_range) / mstep - 1e-9));
  for (int im = ilo; im <= ihi; ++im) {
    const double m = im * mstep;
    double prior_dist = kInf;
    for (double p : priors) prior_dist = std::min(prior_dist, std::abs(m - p));
    if (prior_dist > o.midline_range + 1e-9) continue;
    std::vector<Item> side[2];  // 0: s >= m, 1: s < m
    double cut_cost = 0;
    for (size_t pi = 0; pi < pieces.size(); ++pi) {
      const ArchPiece& pc = pieces[pi];
      double a_pos = 0, a_neg = 0;
      for (size_t v = 0; v < pc.s.size(); ++v) (pc.s[v] >= m ? a_pos : a_neg) += pc.area[v];
      const double total = a_pos + a_neg;
      if (total <= 0) continue;
      const bool cut = std::min(a_pos, a_neg) > 0.2 * total;
      for (int sd = 0; sd < 2; ++sd) {
        const double share = sd == 0 ? a_pos : a_neg;
        if (cut ? share <= 0 : share < 0.5 * total) continue;
        const double sign = sd == 0 ? 1.0 : -1.0;
        double lo = -1e300, hi = 1e300;
        if (cut) (sd == 0 ? lo : hi) = m;
        Item it = make_item(pc, static_cast<int>(pi), lo, hi, m, sign, pc.low ? o.low_extent_trim : 0.0);
        it.discard = pc.discard_cost * (cut ? share / total : 1.0);
        // Cutting a crown at the midline is paid for (by both halves), the more the more even the cut.
        if (cut) cut_cost += 0.5 * o.midline_cut_cost * 2.0 * std::min(a_pos, a_neg) / total;
        side[sd].push_back(it);
      }
    }
    double total = o.midline_weight * prior_dist + cut_cost;
    // Both sides' costs per scale; the two sides of one mouth have teeth of nearly one size, so the scales
    // are chosen together with a cost on their difference.
    // Per side and scale, the best of: no closed space, or one missing tooth whose space has closed
    // (orthodontic extractions: the teeth behind it stand a whole tooth nearer the midline).
    std::vector<double> per_k[2];
    std::vector<int> closed_k[2];
    for (int sd = 0; sd < 2; ++sd) {
      std::sort(side[sd].begin(), side[sd].end(),
                [](const Item& a, const Item& b) { return a.centre < b.centre; });
      solve_side(side[sd], m, sd == 0 ? 1.0 : -1.0, W, o, table, o.min_scale, o.max_scale, &per_k[sd]);
      closed_k[sd].assign(per_k[sd].size(), 0);
      if (side[sd].empty()) {
        std::fill(per_k[sd].begin(), per_k[sd].end(), 0.0);
        continue;
      }
      std::vector<double> alt;
      for (int cp : o.closed_positions) {
        if (cp < 1 || cp > 8) continue;
        solve_side(side[sd], m, sd == 0 ? 1.0 : -1.0, W, o, table, o.min_scale, o.max_scale, &alt, cp);
        for (size_t a = 0; a < alt.size() && a < per_k[sd].size(); ++a)
          if (alt[a] + o.closed_space_cost < per_k[sd][a])
            per_k[sd][a] = alt[a] + o.closed_space_cost, closed_k[sd][a] = cp;
      }
    }
    size_t ka = 0, kb = 0;
    double pair = kInf;
    for (size_t a = 0; a < per_k[0].size(); ++a)
      for (size_t b = 0; b < per_k[1].size(); ++b) {
        const double cst = per_k[0][a] + per_k[1][b] +
                           o.scale_symmetry_weight * o.scale_step *
                               std::abs(static_cast<double>(a) - static_cast<double>(b));
        if (cst < pair) pair = cst, ka = a, kb = b;
      }
    if (!std::isfinite(pair)) continue;
    total += pair;
    std::vector<PartitionTooth> teeth;
    for (int sd = 0; sd < 2; ++sd) {
      auto& items = side[sd];
      const double sign = sd == 0 ? 1.0 : -1.0;
      const double k = o.min_scale + o.scale_step * static_cast<double>(sd == 0 ? ka : kb);
      SideResult r = solve_side(items, m, sign, W, o, table, k, k, nullptr, closed_k[sd][sd == 0 ? ka : kb]);
      for (auto& t : r.teeth) {
        t.fdi += (sd == 0 ? quad_pos : quad_neg) * 10;
        t.centre = m + sign * t.centre;
        teeth.push_back(std::move(t));
      }
    }
    if (total < best.cost) {
      best.cost = total;
      best.midline = m;
      best.teeth = std::move(teeth);
    }
  }
  std::sort(best.teeth.begin(), best.teeth.end(),
            [](const PartitionTooth& a, const PartitionTooth& b) { return a.centre < b.centre; });
  return best;
}

}  // namespace orthoset
