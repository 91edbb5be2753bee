#include "orthoset/segmentation/tooth_segmenter.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <set>

#include "orthoset/mesh/error.hpp"
#include "orthoset/segmentation/contact_refinement.hpp"
#include "orthoset/segmentation/crown_shape.hpp"
#include "orthoset/segmentation/thinning.hpp"

namespace orthoset {
namespace {

constexpr int kProvisionalBase = 900;

// A numbered tooth's size limit (GrowingOptions::tooth_radius, mm): half the mean mesio-distal crown
// width of its type (permanent teeth, positions 1..8; textbook means) plus `margin`. 0 (the options'
// tooth_radius) for a tooth not numbered yet or a negative margin.
double crown_radius(int fdi, double margin) {
  const double width = typical_crown_width(fdi);
  if (margin < 0 || width <= 0) return 0.0;
  return 0.5 * width + margin;
}

// Appends to `vertices` (all flagged in `flags`) the vertices within `rings` rings of those from index
// `from` on, flagging them. Returns where the last ring added starts (`from` when none is): the vertices
// before it have all their neighbours flagged, so a later call may start there and append the same
// vertices in the same order as from 0.
size_t add_rings(const MeshTopology& topo, int rings, std::vector<int>& vertices, std::vector<char>& flags,
                 size_t from = 0) {
  for (int r = 0; r < rings; ++r) {
    const size_t to = vertices.size();
    for (size_t i = from; i < to; ++i)
      for (int w : topo.vertex_neighbors(vertices[i]))
        if (!flags[static_cast<size_t>(w)]) {
          flags[static_cast<size_t>(w)] = 1;
          vertices.push_back(w);
        }
    from = to;
  }
  return from;
}

Curvature compute_curvature(const Mesh& mesh, const SegmentationOptions& o) {
  if (mesh.faces.empty()) throw InvalidInput("segmentation: the mesh has no faces");
  CurvatureOptions co;
  co.radius = o.feature.curvature_radius;
  co.progress = o.progress;
  return principal_curvature(mesh, co);
}

}  // namespace

ToothSegmenter::ToothSegmenter(Mesh mesh, SegmentationOptions options)
    : mesh_(std::move(mesh)),
      options_(std::move(options)),
      topo_(mesh_),
      curvature_(compute_curvature(mesh_, options_)),
      detected_(concave_feature_region(mesh_, topo_, curvature_, options_.feature)),
      painter_(mesh_, topo_, detected_) {
  uncentred_free_radius_ = options_.growing.tooth_free_radius;
  median_edge_ = median_edge_length(mesh_);
  if (options_.crown_shaped_seeds) occlusal_axis_ = least_spread_axis(mesh_);
  report(options_.progress, 0.6, "thinning");
  // The cut's own concavity (a second curvature fit, in parallel itself, on fine meshes only) does not
  // depend on the thinning (serial): both run side by side.
  tbb::parallel_invoke([&] { cut_concavity_ = cut_concavity(mesh_, options_.smoothing); },
                       [&] { rethin_and_barrier(nullptr); });
  // The gingiva is seeded on the scan's border, not on the rims of holes (a hole in a crown would
  // otherwise keep a ring of gingiva inside the tooth).
  for (const auto& loop : boundary_loops(mesh_, topo_)) {
    double length = 0;
    for (size_t i = 0; i < loop.size(); ++i)
      length += (mesh_.positions[static_cast<size_t>(loop[i])] -
                 mesh_.positions[static_cast<size_t>(loop[(i + 1) % loop.size()])])
                    .norm();
    if (length >= options_.min_gum_border) border_.insert(border_.end(), loop.begin(), loop.end());
  }
  growth_ = GrowthState{
      std::vector<int>(mesh_.positions.size(), 0), std::vector<double>(mesh_.positions.size(), 0),
      std::vector<double>(mesh_.positions.size(), 0), std::vector<int>(mesh_.positions.size(), -1)};
  labels_.assign(mesh_.positions.size(), 0);
}

double ToothSegmenter::barrier_at(size_t v) const {
  // What the user painted overrules the detection: a painted vertex is a wall that even a seed's free
  // radius respects (GrowingOptions::painted_wall), an erased one no wall (only its concavity is left).
  const signed char mark = painter_.marks()[v];
  if (mark > 0) return options_.growing.painted_wall;
  return std::max(0.0, -curvature_.k_min[v]) +
         (options_.boundary_walls && boundary_[v] && mark == 0 ? options_.growing.wall : 0.0);
}

void ToothSegmenter::rethin_and_barrier(const PaintStroke* stroke) {
  const auto n = mesh_.positions.size();
  const std::vector<char>& region = painter_.region();
  // Thinning removes the least concave first; painted-in vertices go last, so the skeleton runs along
  // what the user drew wherever that keeps the topology.
  const std::vector<signed char>& marks = painter_.marks();
  auto priority = [&](size_t v) { return marks[v] > 0 ? -1e9 : curvature_.k_min[v]; };
  if (!stroke) {
    boundary_ = region;
    thin_priority_.resize(n);
    for (size_t v = 0; v < n; ++v) thin_priority_[v] = priority(v);
    thin_region(topo_, thin_priority_, boundary_);
    barrier_.resize(n);
    for (size_t v = 0; v < n; ++v) barrier_[v] = barrier_at(v);
    centre_state_.all_changed = true;
    return;
  }
  // Re-thin only around the stroke: there the painted feature comes back in full and is thinned again,
  // with the skeleton outside held fixed (so it reconnects to it).
  const double r = stroke->radius + options_.rethin_margin;
  if (mask_.size() != n) mask_.assign(n, 0);
  std::vector<char>& movable = mask_;
  std::vector<int> ball;
  painter_.grid().for_each_in_box(stroke->center, r, [&](int v) {
    if ((mesh_.positions[static_cast<size_t>(v)] - stroke->center).squaredNorm() <= r * r) ball.push_back(v);
  });
  std::sort(ball.begin(), ball.end());  // the order of a pass over the mesh
  for (int vi : ball) {
    const auto v = static_cast<size_t>(vi);
    movable[v] = 1;
    boundary_[v] = region[v];
    thin_priority_[v] = priority(v);
  }
  thin_region(topo_, thin_priority_, boundary_, &movable);
  changed_barrier_.clear();
  stroke_ball_ = ball;
  for (int v : ball) {
    movable[static_cast<size_t>(v)] = 0;
    double& b = barrier_[static_cast<size_t>(v)];
    const double now = barrier_at(static_cast<size_t>(v));
    if (now != b) changed_barrier_.push_back(v);
    b = now;
  }
  note_barrier_changed(changed_barrier_);
}

void ToothSegmenter::note_barrier_changed(std::span<const int> vertices) {
  // Each listed vertex is checked against each centred seed on the next call: beyond a few strokes' worth
  // every centre is found again instead.
  constexpr size_t kMaxListed = 1 << 14;
  if (centre_state_.all_changed) return;
  if (centre_state_.barrier_changed.size() + vertices.size() > kMaxListed) {
    centre_state_.all_changed = true;
    centre_state_.barrier_changed.clear();
    return;
  }
  centre_state_.barrier_changed.insert(centre_state_.barrier_changed.end(), vertices.begin(), vertices.end());
}

void ToothSegmenter::resegment_after_paint() {
  // Only the teeth on or next to a vertex whose barrier changed can change (and the gingiva near it).
  if (seeds_.empty() || changed_barrier_.empty()) return;
  std::set<int> ids;
  Vec3 centre = Vec3::Zero();
  for (int v : changed_barrier_) {
    centre += mesh_.positions[static_cast<size_t>(v)];
    for (int w : topo_.vertex_neighbors(v))
      if (growth_.labels[static_cast<size_t>(w)] > 0) ids.insert(growth_.labels[static_cast<size_t>(w)]);
  }
  centre /= static_cast<double>(changed_barrier_.size());
  std::vector<Vec3> centres{centre};
  for (int v : changed_barrier_)  // a long stroke: every changed vertex far from the centres is one too
    if ((mesh_.positions[static_cast<size_t>(v)] - centres.back()).norm() > 0.5 * options_.local_gum_radius &&
        (mesh_.positions[static_cast<size_t>(v)] - centre).norm() > 0.5 * options_.local_gum_radius)
      centres.push_back(mesh_.positions[static_cast<size_t>(v)]);
  local_segment(std::vector<int>(ids.begin(), ids.end()), centres, changed_barrier_);
}

int ToothSegmenter::region_id(int seed_index) const {
  const int fdi = seeds_[static_cast<size_t>(seed_index)].fdi;
  return fdi > 0 ? fdi : kProvisionalBase + seed_index;
}

std::vector<Seed> ToothSegmenter::growth_seeds(bool incremental) const {
  std::vector<Seed> out;
  for (size_t i = 0; i < seeds_.size(); ++i) {
    double free =
        crown_free_radius(seeds_[i].fdi, options_.growing.tooth_free_radius, options_.free_radius_margin);
    for (const double cap : {seeds_[i].free_radius, seeds_[i].free_cap})
      if (cap >= 0) free = std::min(free < 0 ? options_.growing.tooth_free_radius : free, cap);
    out.push_back({seeds_[i].vertex, region_id(static_cast<int>(i)),
                   crown_radius(seeds_[i].fdi, options_.crown_radius_margin), free});
  }
  if (options_.crown_shaped_seeds) {
    // A numbered seed of the user's floods with its crown's shape (crown_shape.hpp).
    std::vector<PlacedSeed> placed;
    for (const ToothSeed& t : seeds_)
      placed.push_back({mesh_.positions[static_cast<size_t>(t.vertex)], t.free_radius < 0 ? t.fdi : 0});
    const std::vector<Eigen::Matrix3d> metrics = crown_metrics(placed, occlusal_axis_);
    const std::vector<CrownCell> cells = crown_cells(placed);
    for (size_t i = 0; i < seeds_.size(); ++i) {
      out[i].metric = metrics[i];
      if (options_.crown_cells) out[i].cell_scale = cells[i].scale, out[i].rivals = cells[i].rivals;
    }
    if (options_.crown_centres) {
      const std::vector<int> centres =
          incremental ? crown_centres(mesh_, topo_, barrier_, out, placed, occlusal_axis_, options_.growing,
                                      {}, centre_state_)
                      : crown_centres(mesh_, topo_, barrier_, out, placed, occlusal_axis_, options_.growing);
      for (size_t i = 0; i < seeds_.size(); ++i) out[i].centre_vertex = centres[i];
    }
  }
  const double c2 = options_.gum_seed_clearance * options_.gum_seed_clearance;
  auto far_from_teeth = [&](int v, double limit2) {
    for (const ToothSeed& s : seeds_)
      if ((mesh_.positions[static_cast<size_t>(v)] - mesh_.positions[static_cast<size_t>(s.vertex)])
              .squaredNorm() < limit2)
        return false;
    return true;
  };
  const size_t before = out.size();
  for (int v : border_)
    if (far_from_teeth(v, c2)) out.push_back({v, 0});
  if (out.size() == before) {
    // A closed scan: the gingiva is seeded where it is farthest from every tooth seed.
    std::vector<std::pair<double, int>> d;
    for (int v = 0; v < mesh_.num_vertices(); ++v) {
      double m = std::numeric_limits<double>::infinity();
      for (const ToothSeed& s : seeds_)
        m = std::min(
            m, (mesh_.positions[static_cast<size_t>(v)] - mesh_.positions[static_cast<size_t>(s.vertex)])
                   .norm());
      d.emplace_back(m, v);
    }
    std::sort(d.rbegin(), d.rend());
    for (size_t i = 0; i < std::max<size_t>(1, d.size() / 20); ++i) out.push_back({d[i].second, 0});
  }
  return out;
}

std::vector<Seed> ToothSegmenter::kept_seeds(const std::vector<Seed>& seeds) const {
  // growth_seeds lists the tooth seeds first, in the order of seeds_.
  std::vector<Seed> out;
  if (options_.smoothing.cut_keep_radius <= 0) return out;
  for (size_t i = 0; i < seeds_.size() && i < seeds.size(); ++i)
    if (seeds_[i].free_radius < 0) out.push_back(seeds[i]);
  return out;
}

void ToothSegmenter::full_segment() {
  report(options_.progress, 0.8, "region growing");
  const std::vector<Seed> seeds = growth_seeds();
  growth_ = grow_regions(mesh_, topo_, barrier_, seeds, options_.growing);
  flood_seeds_ = seeds;
  finish(seeds);
}

void ToothSegmenter::local_segment(const std::vector<int>& touched, const std::vector<Vec3>& centres,
                                   std::span<const int> barrier_changed) {
  const auto n = mesh_.positions.size();
  const std::vector<Seed> seeds = growth_seeds();
  // A tooth whose seeds grow differently now (its crown shape or cell changed: a neighbour's seed moved,
  // came or went) floods again too.
  std::vector<int> ids = touched;
  {
    std::map<int, std::vector<const Seed*>> before, now;
    for (const Seed& s : flood_seeds_)
      if (s.label > 0) before[s.label].push_back(&s);
    for (const Seed& s : seeds)
      if (s.label > 0) now[s.label].push_back(&s);
    for (const auto& [label, grown] : now) {
      const auto it = before.find(label);
      bool same = it != before.end() && it->second.size() == grown.size();
      for (size_t k = 0; same && k < grown.size(); ++k) same = same_growth(*grown[k], *it->second[k]);
      if (!same) ids.push_back(label);
    }
  }
  if (mask_.size() != n) mask_.assign(n, 0);
  std::vector<char>& mask = mask_;  // all zero again at the end, even when a step throws
  std::vector<int> region;
  struct Reset {
    std::vector<char>& mask;
    std::vector<int>& region;
    ~Reset() {
      for (int v : region) mask[static_cast<size_t>(v)] = 0;
    }
  } reset{mask, region};
  const double r2 = options_.local_gum_radius * options_.local_gum_radius;
  // The re-flooded teeth, as flags by label (ids holds labels > 0).
  int top = 0;
  for (int l : ids) top = std::max(top, l);
  std::vector<char> is_id(static_cast<size_t>(top) + 1, 0);
  for (int l : ids)
    if (l >= 0) is_id[static_cast<size_t>(l)] = 1;
  // The re-flooded teeth (and the vertices no front reached) by a pass over the labels, the gingiva near
  // the centres from the grid's cells around them (the same set as a pass over the mesh: region is sorted
  // before the flood).
  for (size_t v = 0; v < n; ++v) {
    const int l = growth_.labels[v];
    if (l < 0 || (l <= top && is_id[static_cast<size_t>(l)]))
      mask[v] = 1, region.push_back(static_cast<int>(v));
  }
  for (const Vec3& c : centres)
    painter_.grid().for_each_in_box(c, options_.local_gum_radius, [&](int vi) {
      const auto v = static_cast<size_t>(vi);
      if (!mask[v] && growth_.labels[v] == 0 && (mesh_.positions[v] - c).squaredNorm() < r2)
        mask[v] = 1, region.push_back(vi);
    });
  // Widening: the rest of w's tooth, or the gingiva within local_gum_radius of w.
  std::vector<int> stack;
  auto widen = [&](int w) {
    const int l = growth_.labels[static_cast<size_t>(w)];
    const Vec3 c = mesh_.positions[static_cast<size_t>(w)];
    auto joins = [&](int u) {
      return l > 0 ? growth_.labels[static_cast<size_t>(u)] == l
                   : (mesh_.positions[static_cast<size_t>(u)] - c).squaredNorm() < r2;
    };
    if (mask[static_cast<size_t>(w)]) return;
    mask[static_cast<size_t>(w)] = 1;
    region.push_back(w);
    stack.assign(1, w);
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int u : topo_.vertex_neighbors(v))
        if (!mask[static_cast<size_t>(u)] && joins(u)) {
          if (l == 0 && growth_.labels[static_cast<size_t>(u)] != 0) continue;  // gingiva only
          mask[static_cast<size_t>(u)] = 1;
          region.push_back(u);
          stack.push_back(u);
        }
    }
  };
  // Seeds that appeared or went since the last flood (the gingiva's border seeds move with the teeth's).
  auto key = [](const Seed& s) { return std::pair{s.vertex, s.label}; };
  std::vector<std::pair<int, int>> now, before, changed;
  for (const Seed& s : seeds) now.push_back(key(s));
  for (const Seed& s : flood_seeds_) before.push_back(key(s));
  std::sort(now.begin(), now.end());
  std::sort(before.begin(), before.end());
  std::set_symmetric_difference(now.begin(), now.end(), before.begin(), before.end(),
                                std::back_inserter(changed));
  if (options_.exact_flood)
    for (const auto& [v, l] : changed) widen(v);
  // Flood; where an unchanged vertex next to the re-flooded area would change in a full run, widen and
  // flood again, so that the result is the full run's.
  for (int round = 0; round < 8; ++round) {
    std::sort(region.begin(), region.end());
    const std::vector<int> bad =
        regrow_regions(mesh_, topo_, barrier_, seeds, mask, region, growth_, options_.growing);
    if (bad.empty() || !options_.exact_flood) break;
    for (int w : bad) widen(w);
  }
  if (in_stroke_) flooded_.insert(flooded_.end(), region.begin(), region.end());  // every free list is in it
  flood_seeds_ = seeds;
  // The refinement and clean-up run on the re-flooded area and a margin of rings around it only.
  const size_t open_from = add_rings(topo_, options_.smoothing.band_rings + 2, region, mask);
  finish(seeds, region, barrier_changed, open_from);
}

void ToothSegmenter::full_outlines(const std::vector<Seed>& seeds, const std::vector<int>& flood,
                                   std::vector<int>& precut, std::vector<int>& cut,
                                   std::vector<int>& labels) const {
  // Full run: flood -> outline refinement -> clean-up -> (kept: the labels before the cut) -> cut -> (kept:
  // the cut's labels) -> contact rules (fine mesh) -> tidy. The cut and the contact rules are
  // smooth_outlines' steps of a full run, taken one by one to keep the labels between them.
  precut = flood;
  for (int& l : precut)
    if (l < 0) l = 0;
  refine_outlines(mesh_, topo_, barrier_, seeds, precut, options_.growing, options_.smoothing);
  clean_labels(topo_, seeds, precut, options_.smoothing);
  labels = precut;
  const std::vector<Seed> keep = kept_seeds(seeds);
  for (int pass = 0; pass < options_.smoothing.cut_passes; ++pass)
    cut_outlines(mesh_, topo_, barrier_, seeds, labels, options_.smoothing, {}, cut_concavity_, keep);
  cut = labels;
  if (!cut_concavity_.empty()) {
    refine_contacts(mesh_, topo_, seeds, labels, options_.smoothing.contacts);
    settle_contacts_until_stable(mesh_, topo_, seeds, labels, options_.smoothing.contacts, median_edge_);
  }
  if (options_.smoothing.tidy) tidy_outlines(mesh_, topo_, seeds, labels);
}

std::vector<int> ToothSegmenter::full_run_labels() const {
  const std::vector<Seed> seeds = growth_seeds(false);
  const GrowthState g = grow_regions(mesh_, topo_, barrier_, seeds, options_.growing);
  std::vector<int> precut, cut, labels;
  full_outlines(seeds, g.labels, precut, cut, labels);
  return labels;
}

void ToothSegmenter::finish(const std::vector<Seed>& seeds, std::span<const int> region,
                            std::span<const int> barrier_changed, size_t region_open_from) {
  if (region.empty() || precut_.size() != growth_.labels.size() || cut_.size() != precut_.size()) {
    full_outlines(seeds, growth_.labels, precut_, cut_, labels_);
    report(options_.progress, 1.0, "done");
    return;
  }
  // Incremental: the labels before the cut are updated in the region (with the unchanged ones around as
  // context, as in a full run); only where they changed is the cut redone, within the rings it can move.
  // The refinement and clean-up of an area cut out of the mesh go wrong within a few rings of its edge
  // (a band cut short floods from the cut): they run on the region plus 2 x outline_context_rings, and
  // keep what they give on the region plus outline_context_rings only (the change can spread that far).
  if (mark_.size() != precut_.size()) mark_.assign(precut_.size(), 0);
  std::vector<int> wide(region.begin(), region.end());
  for (int v : wide) mark_[static_cast<size_t>(v)] = 1;
  const int context = options_.outline_context_rings;
  size_t open_from = add_rings(topo_, context, wide, mark_, region_open_from);
  const size_t kept = wide.size();
  add_rings(topo_, context, wide, mark_, open_from);
  for (int v : wide) mark_[static_cast<size_t>(v)] = 0;
  std::vector<int> before;
  before.reserve(wide.size());
  for (int v : wide) {
    before.push_back(precut_[static_cast<size_t>(v)]);
    precut_[static_cast<size_t>(v)] = std::max(0, growth_.labels[static_cast<size_t>(v)]);
  }
  refine_outlines(mesh_, topo_, barrier_, seeds, precut_, options_.growing, options_.smoothing, wide);
  clean_labels(topo_, seeds, precut_, options_.smoothing, wide, &mesh_);
  for (size_t i = kept; i < wide.size(); ++i) precut_[static_cast<size_t>(wide[i])] = before[i];
  wide.resize(kept);
  region = wide;  // from here on: the area whose labels before the cut may have changed
  std::vector<int> recut;
  for (size_t i = 0; i < region.size(); ++i)
    if (precut_[static_cast<size_t>(region[i])] != before[i]) {
      recut.push_back(region[i]);
      mark_[static_cast<size_t>(region[i])] = 1;
    }
  // The cut weighs the barrier: where a stroke changed it, the cut is redone even where the labels before
  // it stayed (an erased groove the cut had followed lets the tooth have its part back).
  for (int v : barrier_changed)
    if (!mark_[static_cast<size_t>(v)]) {
      recut.push_back(v);
      mark_[static_cast<size_t>(v)] = 1;
    }
  if (!recut.empty()) {
    // The cut, too, runs on more than it keeps: its band cut short where the area ends pins the outline
    // there. It is redone on the rings the cut can move plus cut_context_rings, and kept on the first.
    // Where it then changes the first kCheckedRings rings beyond what it keeps (the outline moves farther
    // than that: a full run's would too), the kept area is widened by the rings it can move around them
    // and the cut redone (at most cut_widen_rounds times).
    constexpr int kCheckedRings = 2;
    const int reach = options_.smoothing.cut_rings * options_.smoothing.cut_passes + 2;
    const int cut_context = std::max(options_.cut_context_rings, kCheckedRings);
    // A fine mesh's contact rules (as in a full run's smooth_outlines) decide a vertex from the labels
    // within ContactOptions::rings of it: refine_contacts runs on the cut's area but its outermost rings
    // (whose neighbourhoods reach past what was re-cut), settle_contacts_until_stable on the kept area.
    const bool contacts = !cut_concavity_.empty();
    const int contact_rings = std::min(cut_context - kCheckedRings, options_.smoothing.contacts.rings + 1);
    std::vector<int> old_labels, old_cut, spill;
    size_t grown_from = 0;
    for (int round = 0;; ++round) {
      size_t open = add_rings(topo_, reach, recut, mark_, grown_from);
      if (grown_from > 0) open = 0;  // the kept area's outer ring had its rings given back: not closed
      const size_t cut_kept = recut.size();
      open = add_rings(topo_, kCheckedRings, recut, mark_, open);
      const size_t checked = recut.size();
      open = add_rings(topo_, cut_context - kCheckedRings - contact_rings, recut, mark_, open);
      const size_t refined = recut.size();
      add_rings(topo_, contact_rings, recut, mark_, open);
      // The cut works on cut_ (its context: a full run's cut labels, before the contact rules), the
      // contact rules and the tidying on labels_ (from the cut's labels here, as in a full run).
      old_labels.clear();
      old_cut.clear();
      for (size_t i = 0; i < recut.size(); ++i) {
        const auto v = static_cast<size_t>(recut[i]);
        if (i >= cut_kept) old_labels.push_back(labels_[v]), old_cut.push_back(cut_[v]);
        cut_[v] = precut_[v];
      }
      smooth_outlines(mesh_, topo_, barrier_, seeds, cut_, options_.smoothing, recut, cut_concavity_,
                      kept_seeds(seeds));
      for (int v : recut) labels_[static_cast<size_t>(v)] = cut_[static_cast<size_t>(v)];
      if (contacts) {
        const std::span<const int> all(recut);
        refine_contacts(mesh_, topo_, seeds, labels_, options_.smoothing.contacts, all.first(refined));
        settle_contacts_until_stable(mesh_, topo_, seeds, labels_, options_.smoothing.contacts, median_edge_,
                                     all.first(cut_kept));
      }
      if (options_.smoothing.tidy) tidy_outlines(mesh_, topo_, seeds, labels_, recut);
      spill.clear();
      for (size_t i = cut_kept; i < checked; ++i) {
        const auto v = static_cast<size_t>(recut[i]);
        if (labels_[v] != old_labels[i - cut_kept] || cut_[v] != old_cut[i - cut_kept])
          spill.push_back(recut[i]);
      }
      for (size_t i = cut_kept; i < recut.size(); ++i) {
        const auto v = static_cast<size_t>(recut[i]);
        labels_[v] = old_labels[i - cut_kept];
        cut_[v] = old_cut[i - cut_kept];
        mark_[v] = 0;
      }
      // Where a full run would cut on a wider band than cut_rings (a mesh finer than cut_band / cut_rings:
      // see SmoothingOptions::cut_band), the narrow cut is not a full run's, and widening would spread it.
      if (!spill.empty() &&
          cut_band_rings(mesh_, spill, topo_, options_.smoothing) > options_.smoothing.cut_rings)
        spill.clear();
      if (spill.empty() || round >= options_.cut_widen_rounds) {
        for (size_t i = 0; i < cut_kept; ++i) mark_[static_cast<size_t>(recut[i])] = 0;
        break;
      }
      // The next round starts from the kept area and the checked rings that changed (the rings around
      // these reach the rest again).
      recut.resize(cut_kept);
      grown_from = cut_kept;
      for (int v : spill) {
        mark_[static_cast<size_t>(v)] = 1;
        recut.push_back(v);
      }
    }
  }
  report(options_.progress, 1.0, "done");
}

void ToothSegmenter::set_seeds(std::vector<ToothSeed> seeds) {
  forget_paint_edits();
  for (const auto& s : seeds)
    if (s.vertex < 0 || s.vertex >= mesh_.num_vertices())
      throw InvalidInput("segmentation: a seed vertex is out of range");
  seeds_ = std::move(seeds);
  full_segment();
}

void ToothSegmenter::set_centred_seeds(std::vector<ToothSeed> seeds) {
  options_.growing.tooth_free_radius = options_.centred_seed_free_radius;
  set_seeds(std::move(seeds));
}

void ToothSegmenter::set_uncentred_seeds(std::vector<ToothSeed> seeds) {
  options_.growing.tooth_free_radius = uncentred_free_radius_;
  set_seeds(std::move(seeds));
}

void ToothSegmenter::set_clicked_seeds(std::vector<ToothSeed> seeds) {
  const bool had_axis = options_.crown_shaped_seeds;
  options_ = with_centred_seeds(std::move(options_));
  uncentred_free_radius_ = options_.growing.tooth_free_radius;
  if (options_.crown_shaped_seeds && !had_axis) occlusal_axis_ = least_spread_axis(mesh_);
  set_seeds(std::move(seeds));
}

void ToothSegmenter::set_seeds_with_coarse_cut(std::vector<ToothSeed> seeds) {
  std::vector<double> fine;
  fine.swap(cut_concavity_);
  struct Restore {
    std::vector<double>& to;
    std::vector<double>& from;
    ~Restore() { to.swap(from); }
  } restore{cut_concavity_, fine};
  set_uncentred_seeds(std::move(seeds));
}

void ToothSegmenter::move_seed(int seed_index, int vertex) {
  forget_paint_edits();
  if (seed_index < 0 || seed_index >= static_cast<int>(seeds_.size()) || vertex < 0 ||
      vertex >= mesh_.num_vertices())
    throw InvalidInput("segmentation: move_seed out of range");
  const Vec3 old = mesh_.positions[static_cast<size_t>(seeds_[static_cast<size_t>(seed_index)].vertex)];
  const int id = region_id(seed_index);
  std::vector<int> ids{id};
  const int there = growth_.labels[static_cast<size_t>(vertex)];
  if (there > 0) ids.push_back(there);
  seeds_[static_cast<size_t>(seed_index)].vertex = vertex;
  local_segment(ids, {old, mesh_.positions[static_cast<size_t>(vertex)]});
}

int ToothSegmenter::add_seed(int vertex, int fdi) {
  forget_paint_edits();
  if (vertex < 0 || vertex >= mesh_.num_vertices()) throw InvalidInput("segmentation: add_seed out of range");
  seeds_.push_back({vertex, fdi});
  std::vector<int> ids{region_id(static_cast<int>(seeds_.size()) - 1)};
  const int there = growth_.labels[static_cast<size_t>(vertex)];
  if (there > 0) ids.push_back(there);
  local_segment(ids, {mesh_.positions[static_cast<size_t>(vertex)]});
  return static_cast<int>(seeds_.size()) - 1;
}

void ToothSegmenter::delete_seed(int seed_index) {
  forget_paint_edits();
  if (seed_index < 0 || seed_index >= static_cast<int>(seeds_.size()))
    throw InvalidInput("segmentation: delete_seed out of range");
  seeds_.erase(seeds_.begin() + seed_index);
  full_segment();  // provisional ids of later seeds shift
}

void ToothSegmenter::delete_tooth(int fdi) {
  forget_paint_edits();
  std::erase_if(seeds_, [&](const ToothSeed& s) { return s.fdi == fdi; });
  full_segment();
}

void ToothSegmenter::merge_teeth(int kept, int absorbed) {
  forget_paint_edits();
  std::vector<Vec3> centres;
  for (auto& s : seeds_)
    if (s.fdi == absorbed) {
      s.fdi = kept;
      centres.push_back(mesh_.positions[static_cast<size_t>(s.vertex)]);
    }
  local_segment({kept, absorbed}, centres);
}

void ToothSegmenter::split_tooth(int fdi, int vertex_a, int vertex_b, int new_fdi) {
  forget_paint_edits();
  if (vertex_a < 0 || vertex_b < 0 || vertex_a >= mesh_.num_vertices() || vertex_b >= mesh_.num_vertices())
    throw InvalidInput("segmentation: split_tooth vertex out of range");
  std::erase_if(seeds_, [&](const ToothSeed& s) { return s.fdi == fdi; });
  seeds_.push_back({vertex_a, fdi});
  seeds_.push_back({vertex_b, new_fdi});
  full_segment();
}

void ToothSegmenter::relabel(int old_fdi, int new_fdi) {
  forget_paint_edits();
  for (size_t i = 0; i < seeds_.size(); ++i)
    if (region_id(static_cast<int>(i)) == old_fdi) seeds_[i].fdi = new_fdi;
  for (int& l : growth_.labels)
    if (l == old_fdi) l = new_fdi;
  for (int& l : labels_)
    if (l == old_fdi) l = new_fdi;
  for (int& l : precut_)
    if (l == old_fdi) l = new_fdi;
  for (int& l : cut_)
    if (l == old_fdi) l = new_fdi;
  for (Seed& s : flood_seeds_)
    if (s.label == old_fdi) s.label = new_fdi;
}

void ToothSegmenter::renumber(int old_fdi, int new_fdi) {
  // A number is more than a name: it sets the tooth's size limit, free radius, crown shape and cell (and
  // its neighbours' shapes and cells), and a number already in use joins the two teeth. Where any of that
  // changes, the tooth is grown again (as a full run with the new numbers would), else only the labels
  // change.
  const std::vector<Seed> before = growth_seeds();
  bool joins = false;
  std::vector<Vec3> centres;
  for (size_t i = 0; i < seeds_.size(); ++i) {
    joins = joins || (seeds_[i].fdi == new_fdi && new_fdi > 0);
    if (region_id(static_cast<int>(i)) == old_fdi)
      centres.push_back(mesh_.positions[static_cast<size_t>(seeds_[i].vertex)]);
  }
  relabel(old_fdi, new_fdi);
  if (centres.empty() || old_fdi == new_fdi) return;
  const std::vector<Seed> after = growth_seeds();
  bool same = !joins && before.size() == after.size();
  for (size_t i = 0; same && i < after.size(); ++i)
    same = before[i].vertex == after[i].vertex && same_growth(before[i], after[i]);
  if (!same) local_segment({new_fdi}, centres);
}

namespace {

template <class T>
void diff_into(const std::vector<T>& before, const std::vector<T>& after,
               std::vector<std::tuple<int, T, T>>& out) {
  // A stroke changes a few thousand entries: blocks whose bytes are equal are skipped with memcmp (equal
  // bytes are equal values, and a NaN left as it was restores to itself), the others compared one by one.
  constexpr size_t kBlock = 256;
  size_t v = 0;
  if (before.size() == after.size())
    for (; v + kBlock <= after.size(); v += kBlock) {
      if (std::memcmp(before.data() + v, after.data() + v, kBlock * sizeof(T)) == 0) continue;
      for (size_t u = v; u < v + kBlock; ++u)
        if (before[u] != after[u]) out.emplace_back(static_cast<int>(u), before[u], after[u]);
    }
  for (; v < after.size(); ++v)
    if (v >= before.size() || before[v] != after[v])
      out.emplace_back(static_cast<int>(v), v < before.size() ? before[v] : T{}, after[v]);
}

template <class T>
void apply_changes(const std::vector<std::tuple<int, T, T>>& changes, bool after, std::vector<T>& into) {
  for (const auto& [v, was, now] : changes) into[static_cast<size_t>(v)] = after ? now : was;
}

}  // namespace

void ToothSegmenter::copy_state() {
  // The copy is kept equal to the state by every stroke, undo and redo (copy_edit), so only the first
  // stroke after a seed operation (which drops it) copies the arrays.
  if (before_valid_) return;
  tbb::parallel_invoke([&] { before_.boundary = boundary_; }, [&] { before_.priority = thin_priority_; },
                       [&] { before_.barrier = barrier_; }, [&] { before_.level = growth_.level; },
                       [&] { before_.dist = growth_.dist; }, [&] { before_.growth_labels = growth_.labels; },
                       [&] { before_.origin = growth_.origin; }, [&] { before_.labels = labels_; },
                       [&] { before_.precut = precut_; }, [&] { before_.cut = cut_; });
  before_valid_ = true;
}

ToothSegmenter::PaintEdit ToothSegmenter::diff_state() {
  PaintEdit e;
  // A stroke changes the feature's arrays only in its re-thinned ball (rethin_and_barrier; thin_region
  // removes only movable vertices) and the flood's only in its free vertices (regrow_regions): those are
  // compared there, ascending, which gives the entries a comparison of the whole arrays gives. The labels
  // before and after the cut (whose clean-up may relabel an island beyond its area) are compared whole.
  std::sort(flooded_.begin(), flooded_.end());
  flooded_.erase(std::unique(flooded_.begin(), flooded_.end()), flooded_.end());
  const bool sized =
      before_.boundary.size() == boundary_.size() && before_.priority.size() == thin_priority_.size() &&
      before_.barrier.size() == barrier_.size() && before_.level.size() == growth_.level.size() &&
      before_.dist.size() == growth_.dist.size() && before_.growth_labels.size() == growth_.labels.size() &&
      before_.origin.size() == growth_.origin.size();
  auto diff_at = [](std::span<const int> at, const auto& before, const auto& after, auto& out) {
    for (int v : at)
      if (before[static_cast<size_t>(v)] != after[static_cast<size_t>(v)])
        out.emplace_back(v, before[static_cast<size_t>(v)], after[static_cast<size_t>(v)]);
  };
  // Where `sized`, the feature's and the flood's arrays are compared at `at` only, else whole.
  auto diff = [&](std::span<const int> at, const auto& before, const auto& after, auto& out) {
    if (sized)
      diff_at(at, before, after, out);
    else
      diff_into(before, after, out);
  };
  // Ten independent comparisons, in six lists side by side (each writes its own lists).
  tbb::parallel_invoke(
      [&] {
        diff(stroke_ball_, before_.boundary, boundary_, e.boundary);
        diff(stroke_ball_, before_.priority, thin_priority_, e.priority);
        diff(stroke_ball_, before_.barrier, barrier_, e.barrier);
      },
      [&] {
        diff(flooded_, before_.level, growth_.level, e.level);
        diff(flooded_, before_.dist, growth_.dist, e.dist);
      },
      [&] {
        diff(flooded_, before_.growth_labels, growth_.labels, e.growth_labels);
        diff(flooded_, before_.origin, growth_.origin, e.origin);
      },
      [&] { diff_into(before_.labels, labels_, e.labels); },
      [&] { diff_into(before_.precut, precut_, e.precut); }, [&] { diff_into(before_.cut, cut_, e.cut); });
  return e;
}

void ToothSegmenter::copy_edit(const PaintEdit& e, bool after) {
  const bool same_sizes =
      before_.boundary.size() == boundary_.size() && before_.priority.size() == thin_priority_.size() &&
      before_.barrier.size() == barrier_.size() && before_.level.size() == growth_.level.size() &&
      before_.dist.size() == growth_.dist.size() && before_.growth_labels.size() == growth_.labels.size() &&
      before_.origin.size() == growth_.origin.size() && before_.labels.size() == labels_.size() &&
      before_.precut.size() == precut_.size() && before_.cut.size() == cut_.size();
  if (!same_sizes) {
    before_valid_ = false;
    return;
  }
  apply_changes(e.boundary, after, before_.boundary);
  apply_changes(e.priority, after, before_.priority);
  apply_changes(e.barrier, after, before_.barrier);
  apply_changes(e.level, after, before_.level);
  apply_changes(e.dist, after, before_.dist);
  apply_changes(e.growth_labels, after, before_.growth_labels);
  apply_changes(e.origin, after, before_.origin);
  apply_changes(e.labels, after, before_.labels);
  apply_changes(e.precut, after, before_.precut);
  apply_changes(e.cut, after, before_.cut);
}

void ToothSegmenter::restore(const PaintEdit& e, bool after) {
  apply_changes(e.boundary, after, boundary_);
  apply_changes(e.priority, after, thin_priority_);
  apply_changes(e.barrier, after, barrier_);
  std::vector<int> changed;
  for (const auto& [v, was, now] : e.barrier) changed.push_back(v);
  note_barrier_changed(changed);
  apply_changes(e.level, after, growth_.level);
  apply_changes(e.dist, after, growth_.dist);
  apply_changes(e.growth_labels, after, growth_.labels);
  apply_changes(e.origin, after, growth_.origin);
  apply_changes(e.labels, after, labels_);
  apply_changes(e.precut, after, precut_);
  apply_changes(e.cut, after, cut_);
}

void ToothSegmenter::forget_paint_edits() {
  before_valid_ = false;  // a seed operation changes the segmentation without an edit
  // The feature's part of an edit (boundary, thinning order, barrier) does not depend on the seeds: it
  // stays, so that an undo or redo after a seed change still gives back the feature exactly.
  for (std::vector<PaintEdit>* stack : {&undo_edits_, &redo_edits_})
    for (PaintEdit& e : *stack) {
      e.segmentation = false;
      e.level.clear(), e.dist.clear(), e.growth_labels.clear(), e.origin.clear(), e.labels.clear();
      e.precut.clear(), e.cut.clear();
    }
}

void ToothSegmenter::paint(const PaintStroke& stroke) {
  copy_state();
  before_valid_ = false;  // until the copy has the stroke's changes too (not if a step throws)
  stroke_ball_.clear();
  flooded_.clear();
  in_stroke_ = true;
  painter_.paint(stroke);
  rethin_and_barrier(&stroke);
  try {
    resegment_after_paint();
  } catch (...) {
    in_stroke_ = false;
    throw;
  }
  in_stroke_ = false;
  redo_edits_.clear();
  undo_edits_.push_back(diff_state());
  before_valid_ = true;
  copy_edit(undo_edits_.back(), true);
}

bool ToothSegmenter::undo_paint() {
  return replay_paint(Replay::kUndo);
}

bool ToothSegmenter::redo_paint() {
  return replay_paint(Replay::kRedo);
}

bool ToothSegmenter::replay_paint(Replay direction) {
  const bool redo = direction == Replay::kRedo;
  if (redo ? !painter_.can_redo() : !painter_.can_undo()) return false;
  std::vector<PaintEdit>& from = redo ? redo_edits_ : undo_edits_;
  std::vector<PaintEdit>& to = redo ? undo_edits_ : redo_edits_;
  const PaintStroke undone = redo ? PaintStroke{} : painter_.strokes().back();
  if (redo)
    painter_.redo();
  else
    painter_.undo();
  if (from.empty()) {  // no edit recorded (cannot happen while the stacks follow the painter's)
    forget_paint_edits();
    const PaintStroke s = redo ? painter_.strokes().back() : undone;
    rethin_and_barrier(&s);
    resegment_after_paint();
    return true;
  }
  PaintEdit& e = from.back();
  const bool copied = before_valid_;
  before_valid_ = false;
  restore(e, redo);  // exact where no seed changed since the stroke (or its undo); else the feature only
  if (copied && e.segmentation) {  // the copy follows (a re-segmentation below would leave it behind)
    before_valid_ = true;
    copy_edit(e, redo);
  }
  if (!e.segmentation) {
    // A seed changed since: the feature is given back exactly, and the teeth next to where its barrier
    // changed are re-segmented (as after a stroke).
    changed_barrier_.clear();
    for (const auto& [v, was, now] : e.barrier) changed_barrier_.push_back(v);
    resegment_after_paint();
  }
  to.push_back(std::move(e));
  from.pop_back();
  return true;
}

ToothLabels ToothSegmenter::tooth_labels(Jaw jaw) const {
  ToothLabels out;
  out.jaw = jaw;
  out.labels = labels_;
  std::set<int> teeth;
  for (int l : labels_)
    if (l > 0) teeth.insert(l);
  std::map<int, int> inst;
  int k = 0;
  for (int t : teeth) inst[t] = ++k;
  out.instances.resize(labels_.size());
  for (size_t v = 0; v < labels_.size(); ++v) out.instances[v] = labels_[v] > 0 ? inst[labels_[v]] : 0;
  return out;
}

}  // namespace orthoset
