#include "orthoset/segmentation/boundary_smoothing.hpp"

// Boost's BK max flow trips GCC's -Wmaybe-uninitialized on an iterator it assigns before use (a false
// positive inside Boost); it is silenced for this file's instantiation only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/segmentation/contact_refinement.hpp"

namespace orthoset {
namespace {

// Relabels the piece `comp` (label `lab`) with the label most of its surroundings carry (`around`:
// label -> count; the first of equal counts wins). Returns true if it changed.
bool give_to_majority(const std::vector<int>& comp, const std::map<int, int>& around, int lab,
                      std::vector<int>& labels) {
  int best = lab, top = 0;
  for (const auto& [l, c] : around)
    if (c > top) top = c, best = l;
  if (best == lab) return false;
  for (int v : comp) labels[static_cast<size_t>(v)] = best;
  return true;
}

// Reassigns connected pieces of each label that contain no seed of that label. Returns true if changed.
bool reassign_islands(const MeshTopology& topo, std::span<const Seed> seeds, std::vector<int>& labels) {
  const int n = topo.num_vertices();
  std::vector<char> keep(static_cast<size_t>(n), 0);
  std::vector<int> stack;
  for (const Seed& s : seeds) {
    if (s.vertex < 0 || s.vertex >= n || labels[static_cast<size_t>(s.vertex)] != s.label ||
        keep[static_cast<size_t>(s.vertex)])
      continue;
    stack.assign(1, s.vertex);
    keep[static_cast<size_t>(s.vertex)] = 1;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : topo.vertex_neighbors(v))
        if (!keep[static_cast<size_t>(w)] && labels[static_cast<size_t>(w)] == s.label) {
          keep[static_cast<size_t>(w)] = 1;
          stack.push_back(w);
        }
    }
  }
  bool changed = false;
  std::vector<char> seen(static_cast<size_t>(n), 0);
  std::vector<int> comp;
  for (int s = 0; s < n; ++s) {
    if (keep[static_cast<size_t>(s)] || seen[static_cast<size_t>(s)]) continue;
    const int lab = labels[static_cast<size_t>(s)];
    comp.clear();
    stack.assign(1, s);
    seen[static_cast<size_t>(s)] = 1;
    std::map<int, int> around;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      comp.push_back(v);
      for (int w : topo.vertex_neighbors(v)) {
        const int lw = labels[static_cast<size_t>(w)];
        if (lw == lab) {
          if (!seen[static_cast<size_t>(w)] && !keep[static_cast<size_t>(w)]) {
            seen[static_cast<size_t>(w)] = 1;
            stack.push_back(w);
          }
        } else {
          ++around[lw];
        }
      }
    }
    changed = give_to_majority(comp, around, lab, labels) || changed;
  }
  return changed;
}

// Local form: only the pieces that hold a vertex of `region` are checked; a piece is left as soon as a seed
// of its label is found in it, so the cost follows the changed area, not the mesh.
// With `mesh`, a piece of a tooth label that has one seed is searched nearest-to-the-seed first (a
// best-first search): a seeded piece is left sooner, an unseeded one is still searched whole, so the
// result is the same as the depth-first search's.
bool reassign_islands_near(const MeshTopology& topo, std::span<const Seed> seeds,
                           const std::vector<int>& seed_label, std::vector<int>& labels,
                           std::span<const int> region, const Mesh* mesh) {
  const auto n = static_cast<size_t>(topo.num_vertices());
  enum : char { kUnseen, kQueued, kSeeded, kDone };
  thread_local std::vector<char> state;  // per thread, all kUnseen between calls
  if (state.size() != n) state.assign(n, kUnseen);
  thread_local std::vector<int> stack, comp, touched;
  // The labels around a piece and their counts (a piece has few neighbour labels: a linear search).
  thread_local std::vector<std::pair<int, int>> around;
  touched.clear();
  // The seed vertex of each label that has exactly one (-2: several, or the gingiva's).
  thread_local std::vector<int> only_seed;
  only_seed.clear();
  if (mesh)
    for (const Seed& sd : seeds) {
      if (sd.label <= 0 || sd.vertex < 0 || static_cast<size_t>(sd.vertex) >= n) continue;
      const auto l = static_cast<size_t>(sd.label);
      if (l >= only_seed.size()) only_seed.resize(l + 1, -1);
      only_seed[l] = only_seed[l] == -1 ? sd.vertex : -2;
    }
  thread_local std::vector<std::pair<double, int>> heap;  // (squared distance to the seed, vertex)
  bool changed = false;
  for (int s : region) {
    if (state[static_cast<size_t>(s)] != kUnseen) continue;
    const int lab = labels[static_cast<size_t>(s)];
    comp.clear();
    state[static_cast<size_t>(s)] = kQueued;
    around.clear();
    bool seeded = false;
    const int target =
        lab > 0 && static_cast<size_t>(lab) < only_seed.size() ? only_seed[static_cast<size_t>(lab)] : -1;
    const bool guided = target >= 0;
    const Vec3 aim = guided ? mesh->positions[static_cast<size_t>(target)] : Vec3::Zero();
    auto push = [&](int w) {
      if (!guided) {
        stack.push_back(w);
        return;
      }
      heap.emplace_back((mesh->positions[static_cast<size_t>(w)] - aim).squaredNorm(), w);
      std::push_heap(heap.begin(), heap.end(), std::greater<>{});
    };
    stack.clear();
    heap.clear();
    push(s);
    while ((guided ? !heap.empty() : !stack.empty()) && !seeded) {
      int v;
      if (guided) {
        std::pop_heap(heap.begin(), heap.end(), std::greater<>{});
        v = heap.back().second;
        heap.pop_back();
      } else {
        v = stack.back();
        stack.pop_back();
      }
      comp.push_back(v);
      seeded = seed_label[static_cast<size_t>(v)] == lab;
      for (int w : topo.vertex_neighbors(v)) {
        const int lw = labels[static_cast<size_t>(w)];
        char& sw = state[static_cast<size_t>(w)];
        if (lw == lab) {
          if (sw == kSeeded) seeded = true;  // reaches a piece already known to hold its seed
          if (sw == kUnseen) {
            sw = kQueued;
            push(w);
          }
        } else {
          auto it = std::find_if(around.begin(), around.end(), [lw](const auto& e) { return e.first == lw; });
          if (it == around.end())
            around.emplace_back(lw, 1);
          else
            ++it->second;
        }
      }
    }
    // A seeded piece is left as soon as its seed is found: what was reached is marked, so a later search
    // from another of its vertices stops on reaching it.
    const char mark = seeded ? kSeeded : kDone;
    for (const auto& e : heap) stack.push_back(e.second);
    for (int v : comp) state[static_cast<size_t>(v)] = mark;
    for (int v : stack) state[static_cast<size_t>(v)] = mark;
    touched.insert(touched.end(), comp.begin(), comp.end());
    touched.insert(touched.end(), stack.begin(), stack.end());
    if (!seeded) {
      // The label most of the surroundings carry, the smallest of equal counts (as give_to_majority).
      std::sort(around.begin(), around.end());
      int best = lab, top = 0;
      for (const auto& [l, c] : around)
        if (c > top) top = c, best = l;
      if (best != lab) {
        for (int v : comp) labels[static_cast<size_t>(v)] = best;
        changed = true;
      }
    }
  }
  for (int v : touched) state[static_cast<size_t>(v)] = kUnseen;
  return changed;
}

// One majority sweep over `vertices` (see the header). Returns true if a label changed.
bool majority_sweep(const MeshTopology& topo, const std::vector<char>& is_seed, std::span<const int> vertices,
                    std::vector<int>& labels, std::vector<std::pair<int, int>>& updates) {
  updates.clear();
  for (int v : vertices) {
    if (is_seed[static_cast<size_t>(v)]) continue;
    const auto nb = topo.vertex_neighbors(v);
    const int own = labels[static_cast<size_t>(v)];
    bool mixed = false;
    for (int w : nb) mixed = mixed || labels[static_cast<size_t>(w)] != own;
    if (!mixed) continue;
    int best = own, top = 0;
    for (int w : nb) {
      const int l = labels[static_cast<size_t>(w)];
      if (l == own) continue;
      int c = 0;
      for (int u : nb) c += labels[static_cast<size_t>(u)] == l;
      if (c > top) top = c, best = l;
    }
    if (2 * top > static_cast<int>(nb.size())) updates.emplace_back(v, best);
  }
  for (const auto& [v, l] : updates) labels[static_cast<size_t>(v)] = l;
  return !updates.empty();
}

// Maximum flow on a small graph (Boost's Boykov-Kolmogorov, made for such cut problems on grids and
// meshes: near-linear here, where Dinic needed a phase per arc of the band's length). The graph is a
// compressed sparse row graph with the properties in flat arrays (an adjacency_list allocates every edge's
// properties); each vertex's out-edges are kept in the order they were added, the order the algorithm
// visits them in, so the cut is the one an adjacency_list built by the same calls gives.
class MaxFlow {
 public:
  void reset(int nodes) {
    nodes_ = static_cast<Index>(nodes);
    tail_.clear();
    head_.clear();
    cap_.clear();
  }
  void add(int u, int v, double cap_uv, double cap_vu) {  // arc 2k = u->v, its reverse 2k+1 = v->u
    tail_.push_back(static_cast<Index>(u)), head_.push_back(static_cast<Index>(v)), cap_.push_back(cap_uv);
    tail_.push_back(static_cast<Index>(v)), head_.push_back(static_cast<Index>(u)), cap_.push_back(cap_vu);
  }
  void run(int s, int t) {
    // Arcs sorted by tail, stably (a counting sort): pos_[a] = arc a's place in the row graph.
    const Index m = static_cast<Index>(tail_.size());
    start_.assign(static_cast<size_t>(nodes_) + 1, 0);
    for (Index u : tail_) ++start_[static_cast<size_t>(u) + 1];
    for (Index v = 0; v < nodes_; ++v) start_[v + 1] += start_[v];
    pos_.resize(m);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (Index a = 0; a < m; ++a) pos_[a] = fill_[tail_[a]]++;
    sorted_.resize(m);
    capacity_.resize(m);
    for (Index a = 0; a < m; ++a) {
      sorted_[pos_[a]] = {tail_[a], head_[a]};
      capacity_[pos_[a]] = cap_[a];
    }
    graph_ = Graph(boost::edges_are_sorted, sorted_.begin(), sorted_.end(), nodes_);
    residual_.assign(m, 0.0);
    reverse_.resize(m);
    for (Index a = 0; a < m; ++a) reverse_[pos_[a]] = Edge(head_[a], pos_[a ^ 1]);
    color_.assign(nodes_, boost::white_color);
    distance_.assign(nodes_, 0);
    predecessor_.assign(nodes_, Edge());
    const auto edge_index = boost::get(boost::edge_index, graph_);
    const auto vertex_index = boost::get(boost::vertex_index, graph_);
    boost::boykov_kolmogorov_max_flow(graph_,
                                      boost::make_iterator_property_map(capacity_.begin(), edge_index),
                                      boost::make_iterator_property_map(residual_.begin(), edge_index),
                                      boost::make_iterator_property_map(reverse_.begin(), edge_index),
                                      boost::make_iterator_property_map(predecessor_.begin(), vertex_index),
                                      boost::make_iterator_property_map(color_.begin(), vertex_index),
                                      boost::make_iterator_property_map(distance_.begin(), vertex_index),
                                      vertex_index, static_cast<Index>(s), static_cast<Index>(t));
  }
  /// After run(): the source side of a minimum cut (the source's search tree).
  void source_side(int s, std::vector<char>& in) const {
    const auto source_color = color_[static_cast<size_t>(s)];
    in.assign(nodes_, 0);
    for (Index v = 0; v < nodes_; ++v) in[v] = color_[v] == source_color;
  }

 private:
  // 32-bit vertex and arc indices (a band has far fewer than 2^32 arcs): half the memory of size_t ones
  // for the row graph, its reverse arcs and the sort, which the algorithm walks over and over. The
  // algorithm and the order it visits arcs in do not depend on the index type.
  using Index = std::uint32_t;
  using Graph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, boost::no_property,
                                                   boost::no_property, Index, Index>;
  using Edge = boost::graph_traits<Graph>::edge_descriptor;
  Index nodes_ = 0;
  std::vector<Index> tail_, head_;
  std::vector<double> cap_;
  std::vector<Index> start_, fill_, pos_;
  std::vector<std::pair<Index, Index>> sorted_;
  std::vector<double> capacity_, residual_;
  std::vector<Edge> reverse_, predecessor_;
  std::vector<boost::default_color_type> color_;
  std::vector<long> distance_;
  Graph graph_;
};
#pragma GCC diagnostic pop

}  // namespace

double median_edge_length(const Mesh& mesh) {
  if (mesh.faces.empty()) return 0;
  std::vector<double> edges;
  edges.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces)  // one edge per face: about a third of the edges, evenly spread
    edges.push_back(
        (mesh.positions[static_cast<size_t>(f[0])] - mesh.positions[static_cast<size_t>(f[1])]).norm());
  const auto mid = edges.begin() + static_cast<std::ptrdiff_t>(edges.size() / 2);
  std::nth_element(edges.begin(), mid, edges.end());
  return *mid;
}

namespace {

// Repeats `rule` (a settle_contacts_on_planes-like call: labels, region, changed) until it changes
// nothing, at most `sweeps` times: the first sweep decides `region` (all vertices when it is empty), each
// later one the vertices changed by the sweep before and their neighbours.
template <class Rule>
void repeat_until_stable(const MeshTopology& topo, size_t n, std::span<const int> region, int sweeps,
                         Rule&& rule) {
  // Per-thread work arrays (`queued` all zero between calls): a sweep's cost follows what it decides.
  thread_local std::vector<char> queued;
  thread_local std::vector<int> next, changed;
  if (queued.size() != n) queued.assign(n, 0);
  next.assign(region.begin(), region.end());
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    changed.clear();
    if (rule(std::span<const int>(next), &changed) == 0) return;
    next.clear();
    for (int v : changed) {
      for (int w : topo.vertex_neighbors(v))
        if (!queued[static_cast<size_t>(w)]) queued[static_cast<size_t>(w)] = 1, next.push_back(w);
      if (!queued[static_cast<size_t>(v)]) queued[static_cast<size_t>(v)] = 1, next.push_back(v);
    }
    for (int v : next) queued[static_cast<size_t>(v)] = 0;
  }
}
}  // namespace

void settle_contacts_until_stable(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                                  std::vector<int>& labels, const ContactOptions& options, double median_edge,
                                  std::span<const int> region) {
  if (!(options.plane_fine_below > 0) || options.plane_sweeps <= 1 || mesh.faces.empty() ||
      median_edge >= options.plane_fine_below) {
    settle_contacts_on_planes(mesh, topo, seeds, labels, options, region, nullptr, median_edge);
  } else {
    ContactOptions fine = options;
    fine.plane_radius = options.plane_fine_radius;
    repeat_until_stable(topo, labels.size(), region, options.plane_sweeps,
                        [&](std::span<const int> r, std::vector<int>* changed) {
                          return settle_contacts_on_planes(mesh, topo, seeds, labels, fine, r, changed,
                                                           median_edge);
                        });
  }
  repeat_until_stable(topo, labels.size(), region, options.gum_sweeps,
                      [&](std::span<const int> r, std::vector<int>* changed) {
                        return release_gum_on_normals(mesh, topo, seeds, labels, options, median_edge, r,
                                                      changed);
                      });
}

void smooth_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                     std::span<const Seed> seeds, std::vector<int>& labels, const SmoothingOptions& options,
                     std::span<const int> region, std::span<const double> concavity,
                     std::span<const Seed> keep) {
  for (int pass = 0; pass < options.cut_passes; ++pass)
    cut_outlines(mesh, topo, barrier, seeds, labels, options, region, concavity, keep);
  if (!concavity.empty() && region.empty()) {
    refine_contacts(mesh, topo, seeds, labels, options.contacts);
    settle_contacts_until_stable(mesh, topo, seeds, labels, options.contacts, median_edge_length(mesh));
  }
}

std::vector<double> cut_concavity(const Mesh& mesh, const SmoothingOptions& options) {
  if (options.cut_fine_below <= 0 || mesh.faces.empty()) return {};
  if (median_edge_length(mesh) >= options.cut_fine_below) return {};
  CurvatureOptions co;
  co.radius = options.cut_curvature_radius;
  const Curvature k = principal_curvature(mesh, co);
  std::vector<double> out(k.k_min.size());
  for (size_t v = 0; v < out.size(); ++v) out[v] = std::max(0.0, -k.k_min[v]);
  return out;
}

int cut_band_rings(const Mesh& mesh, std::span<const int> outline, const MeshTopology& topo,
                   const SmoothingOptions& options) {
  if (options.cut_rings <= 0 || options.cut_band <= 0) return std::max(0, options.cut_rings);
  double length = 0;
  int edges = 0;
  for (int v : outline)
    for (int w : topo.vertex_neighbors(v)) {
      length += (mesh.positions[static_cast<size_t>(v)] - mesh.positions[static_cast<size_t>(w)]).norm();
      ++edges;
    }
  if (edges == 0 || !(length > 0)) return options.cut_rings;
  const double rings = std::ceil(options.cut_band * edges / length);
  return rings < options.cut_rings
             ? options.cut_rings
             : static_cast<int>(std::min(rings, static_cast<double>(options.cut_max_rings)));
}

void cut_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                  std::span<const Seed> seeds, std::vector<int>& labels, const SmoothingOptions& options,
                  std::span<const int> region, std::span<const double> concavity_in,
                  std::span<const Seed> keep) {
  if (options.cut_rings <= 0) return;
  const int n = topo.num_vertices();
  // Per-thread work arrays, neutral between calls (a local update costs what it touches).
  thread_local std::vector<char> allowed;
  thread_local std::vector<int> seed_label, local;
  if (allowed.size() != static_cast<size_t>(n)) {
    allowed.assign(static_cast<size_t>(n), 0);
    seed_label.assign(static_cast<size_t>(n), -1);
    local.assign(static_cast<size_t>(n), -1);
  }
  for (int v : region) allowed[static_cast<size_t>(v)] = 1;
  auto may = [&](int v) { return region.empty() || allowed[static_cast<size_t>(v)]; };
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) seed_label[static_cast<size_t>(s.vertex)] = s.label;
  // Teeth to cut, with their outline vertices: outline[t] for label t, taken in increasing label order
  // (per-thread lists, kept empty between calls; `teeth` lists the labels that have one).
  thread_local std::vector<std::vector<int>> outline;
  thread_local std::vector<int> teeth;
  teeth.clear();
  auto add_to = [&](int l, int v) {
    if (static_cast<size_t>(l) >= outline.size()) outline.resize(static_cast<size_t>(l) + 1);
    std::vector<int>& o = outline[static_cast<size_t>(l)];
    if (o.empty()) teeth.push_back(l);
    o.push_back(v);
  };
  auto add_outline = [&](int v) {
    const int l = labels[static_cast<size_t>(v)];
    for (int w : topo.vertex_neighbors(v))
      if (labels[static_cast<size_t>(w)] != l) {
        if (l > 0) add_to(l, v);
        const int lw = labels[static_cast<size_t>(w)];
        if (lw > 0) add_to(lw, w);
      }
  };
  if (region.empty())
    for (int v = 0; v < n; ++v) add_outline(v);
  else
    for (int v : region) add_outline(v);
  std::sort(teeth.begin(), teeth.end());
  thread_local std::vector<int> band, ring, next, seen;
  thread_local std::vector<char> side;
  thread_local MaxFlow flow;
  // A tooth's concavities are shifted down by `shift` (its groove's excess over cut_sharp_groove), and
  // its outer share is `outer_share` (see SmoothingOptions).
  double shift = 0, outer_share = options.cut_outer_share;
  // What the cut weighs at a vertex: the barrier, or where the cut has a concavity of its own, that one
  // (the thinned boundary then no wall; paint still is).
  auto measured = [&](int v) {
    const double b = barrier[static_cast<size_t>(v)];
    return concavity_in.empty() || b >= options.cut_paint_from ? b : concavity_in[static_cast<size_t>(v)];
  };
  auto concavity = [&](int v) { return std::min(measured(v), options.cut_max_concavity + shift) - shift; };
  thread_local std::vector<double> groove, band_concavity;
  thread_local std::vector<Vec3> keep_at;  // the seed positions of the tooth being cut
  for (const int t : teeth) {
    std::vector<int>& starts = outline[static_cast<size_t>(t)];
    std::sort(starts.begin(), starts.end());
    starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
    // The groove's concavity: the median over the outline's vertices that are no wall.
    shift = 0;
    outer_share = options.cut_outer_share;
    if (options.cut_sharp_groove > 0) {
      groove.clear();
      for (int v : starts)
        if (barrier[static_cast<size_t>(v)] < options.cut_wall_from) groove.push_back(measured(v));
      if (!groove.empty()) {
        const auto mid = groove.begin() + static_cast<std::ptrdiff_t>((groove.size() - 1) / 2);
        std::nth_element(groove.begin(), mid, groove.end());
        if (*mid > options.cut_sharp_groove) {
          shift = *mid - options.cut_sharp_groove;
          outer_share = options.cut_sharp_outer_share;
        }
      }
    }
    // The tooth's seeds in `keep`: its vertices within cut_keep_radius of one stay the tooth's.
    keep_at.clear();
    if (options.cut_keep_radius > 0)
      for (const Seed& sd : keep)
        if (sd.label == t && sd.vertex >= 0 && sd.vertex < n)
          keep_at.push_back(mesh.positions[static_cast<size_t>(sd.vertex)]);
    const double keep2 = options.cut_keep_radius * options.cut_keep_radius;
    auto near_seed = [&](int u) {
      for (const Vec3& c : keep_at)
        if ((mesh.positions[static_cast<size_t>(u)] - c).squaredNorm() < keep2) return true;
      return false;
    };
    // The band: `rings` rings on each side of the outline (both sides of every outline edge). Returns
    // true when the cut reached the band's outermost ring (the outline wants to move farther).
    int last_ring = 0;  // band[last_ring..] is the outermost ring
    auto build_and_cut = [&](int rings) {
      band.clear();
      for (int v : starts)
        for (int w : topo.vertex_neighbors(v))
          for (int u : {v, w})
            if (local[static_cast<size_t>(u)] < 0 && may(u) &&
                (labels[static_cast<size_t>(u)] == t) != (labels[static_cast<size_t>(v == u ? w : v)] == t)) {
              local[static_cast<size_t>(u)] = static_cast<int>(band.size());
              band.push_back(u);
            }
      ring = band;
      last_ring = 0;
      for (int r = 1; r < rings; ++r) {
        next.clear();
        last_ring = static_cast<int>(band.size());
        for (int v : ring)
          for (int w : topo.vertex_neighbors(v))
            if (local[static_cast<size_t>(w)] < 0 && may(w)) {
              local[static_cast<size_t>(w)] = static_cast<int>(band.size());
              band.push_back(w);
              next.push_back(w);
            }
        ring.swap(next);
      }
      const int src = static_cast<int>(band.size()), snk = src + 1;
      flow.reset(snk + 1);
      constexpr double kInf = 1e30;
      // The band's concavities, once per vertex (each is read from every edge it lies on).
      band_concavity.resize(band.size());
      for (size_t i = 0; i < band.size(); ++i) band_concavity[i] = concavity(band[i]);
      auto concavity_at = [&](int v, int j) {
        return j >= 0 ? band_concavity[static_cast<size_t>(j)] : concavity(v);
      };
      // The cost of an arc from tail (on the tooth's side) to head (outside it); j_tail, j_head: their
      // places in the band (-1: outside it).
      auto cost = [&](int tail, int j_tail, int head, int j_head) {
        const double share = labels[static_cast<size_t>(head)] == 0 ? outer_share : 0.5;
        const double c = share * concavity_at(head, j_head) + (1 - share) * concavity_at(tail, j_tail);
        const double len =
            (mesh.positions[static_cast<size_t>(tail)] - mesh.positions[static_cast<size_t>(head)]).norm();
        return len * (options.cut_floor + std::exp(-options.cut_beta * c));
      };
      for (size_t i = 0; i < band.size(); ++i) {
        const int u = band[i];
        const int iu = static_cast<int>(i);
        const int sl = seed_label[static_cast<size_t>(u)];
        const bool u_gum = labels[static_cast<size_t>(u)] == 0;
        if (sl == t || (labels[static_cast<size_t>(u)] == t && near_seed(u))) flow.add(src, iu, kInf, 0);
        if (sl >= 0 && sl != t) flow.add(iu, snk, kInf, 0);
        for (int w : topo.vertex_neighbors(u)) {
          const int j = local[static_cast<size_t>(w)];
          if (j >= 0) {
            if (w > u) {
              const double uw = cost(u, iu, w, j);
              // Both ways the same where neither end is gingiva (both shares 0.5; the sum and the
              // length are symmetric to the last bit): computed once.
              const bool same = (!u_gum && labels[static_cast<size_t>(w)] != 0) || outer_share == 0.5;
              flow.add(iu, j, uw, same ? uw : cost(w, j, u, iu));
            }
          } else if (labels[static_cast<size_t>(w)] == t) {
            flow.add(src, iu, cost(w, -1, u, iu), 0);
          } else {
            flow.add(iu, snk, cost(u, iu, w, -1), 0);
          }
        }
      }
      flow.run(src, snk);
      flow.source_side(src, side);
      if (rings <= 1) return false;
      for (size_t i = static_cast<size_t>(last_ring); i < band.size(); ++i)
        if (static_cast<bool>(side[i]) != (labels[static_cast<size_t>(band[i])] == t)) return true;
      return false;
    };
    // The band spans cut_rings rings, and in a full run cut_band_rings where the cut on cut_rings reaches
    // its edge (a tooth whose outline wants to move farther, e.g. a flood of many rings on a fine mesh).
    const int wide = region.empty() ? cut_band_rings(mesh, starts, topo, options) : options.cut_rings;
    if (build_and_cut(std::min(wide, options.cut_rings)) && wide > options.cut_rings) {
      for (int u : band) local[static_cast<size_t>(u)] = -1;
      build_and_cut(wide);
    }
    starts.clear();
    // The tooth's size before and after (its vertices outside the band stay).
    int before = 0, lost = 0;
    {
      std::vector<int>& stack = ring;
      stack.clear();
      for (size_t i = 0; i < band.size(); ++i)
        if (labels[static_cast<size_t>(band[i])] == t) {
          stack.push_back(band[i]);
          lost += !side[i];
        } else {
          lost -= side[i];
        }
      seen = stack;
      for (int v : stack) local[static_cast<size_t>(v)] -= n + 1;  // mark visited (restored below)
      // The size is only compared with cut_min_kept: once `before` vertices are found that keep enough,
      // the whole tooth would too (the test is monotone in `before` for cut_min_kept < 1), so the search
      // stops there. Counting pops as the full search does, a lower bound of `before` is the popped
      // count plus what is still on the stack.
      const bool can_stop = options.cut_min_kept < 0.99;
      while (!stack.empty()) {
        if (can_stop) {
          const int known = before + static_cast<int>(stack.size());
          if (!(known - lost < options.cut_min_kept * known)) {
            before = known;
            break;
          }
        }
        const int v = stack.back();
        stack.pop_back();
        ++before;
        for (int w : topo.vertex_neighbors(v))
          if (labels[static_cast<size_t>(w)] == t && local[static_cast<size_t>(w)] >= -1) {
            local[static_cast<size_t>(w)] -= n + 1;
            seen.push_back(w);
            stack.push_back(w);
          }
      }
      for (int v : seen) local[static_cast<size_t>(v)] += n + 1;
    }
    if (before - lost < options.cut_min_kept * before) {
      for (int u : band) local[static_cast<size_t>(u)] = -1;
      continue;
    }
    // Gained vertices become the tooth's; given-up ones take the label next to them (a flood from the
    // vertices that keep a label other than the tooth's).
    std::vector<int>& released = next;
    released.clear();
    for (size_t i = 0; i < band.size(); ++i) {
      const int u = band[i];
      if (side[i])
        labels[static_cast<size_t>(u)] = t;
      else if (labels[static_cast<size_t>(u)] == t)
        released.push_back(u), labels[static_cast<size_t>(u)] = -2;
    }
    for (size_t k = 0; k < released.size(); ++k) {  // breadth-first: each takes a labelled neighbour
      const int u = released[k];
      if (labels[static_cast<size_t>(u)] != -2) continue;
      int best = -2;
      for (int w : topo.vertex_neighbors(u)) {
        const int lw = labels[static_cast<size_t>(w)];
        if (lw != t && lw != -2) best = best == -2 ? lw : std::min(best, lw);
      }
      if (best == -2) {
        released.push_back(u);  // no labelled neighbour yet: try again later
        if (released.size() > 4 * band.size() + 16)
          best = 0;
        else
          continue;
      }
      labels[static_cast<size_t>(u)] = best;
    }
    for (int u : band) local[static_cast<size_t>(u)] = -1;
  }
  for (int v : region) allowed[static_cast<size_t>(v)] = 0;
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) seed_label[static_cast<size_t>(s.vertex)] = -1;
}

void clean_labels(const MeshTopology& topo, std::span<const Seed> seeds, std::vector<int>& labels,
                  const SmoothingOptions& options, std::span<const int> region, const Mesh* mesh) {
  const int n = topo.num_vertices();
  for (int& l : labels)
    if (l < 0) l = 0;
  thread_local std::vector<char> is_seed;    // per thread, all zero between calls
  thread_local std::vector<int> seed_label;  // per thread, all -1 between calls
  if (is_seed.size() != static_cast<size_t>(n)) {
    is_seed.assign(static_cast<size_t>(n), 0);
    seed_label.assign(static_cast<size_t>(n), -1);
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) {
      is_seed[static_cast<size_t>(s.vertex)] = 1;
      seed_label[static_cast<size_t>(s.vertex)] = s.label;
    }
  auto islands = [&] {
    return region.empty() ? reassign_islands(topo, seeds, labels)
                          : reassign_islands_near(topo, seeds, seed_label, labels, region, mesh);
  };
  for (int round = 0; round < 4 && islands(); ++round) {
  }
  std::vector<int> all;
  if (region.empty()) {
    all.resize(static_cast<size_t>(n));
    for (int v = 0; v < n; ++v) all[static_cast<size_t>(v)] = v;
  }
  const std::span<const int> sweep = region.empty() ? std::span<const int>(all) : region;
  std::vector<std::pair<int, int>> updates;
  for (int it = 0; it < options.iterations && majority_sweep(topo, is_seed, sweep, labels, updates); ++it) {
  }
  for (int round = 0; round < 2 && islands(); ++round) {
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) {
      is_seed[static_cast<size_t>(s.vertex)] = 0;
      seed_label[static_cast<size_t>(s.vertex)] = -1;
    }
}

void refine_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                     std::span<const Seed> seeds, std::vector<int>& labels, const GrowingOptions& growing,
                     const SmoothingOptions& options, std::span<const int> region) {
  if (options.band_rings <= 0) return;
  const int n = topo.num_vertices();
  // Per-thread work arrays, all zero between calls (a local update costs what it touches).
  thread_local std::vector<char> band, allowed;
  thread_local GrowthState st;
  if (band.size() != static_cast<size_t>(n)) {
    band.assign(static_cast<size_t>(n), 0);
    allowed.assign(static_cast<size_t>(n), 0);
    st = GrowthState{
        std::vector<int>(static_cast<size_t>(n), -1), std::vector<double>(static_cast<size_t>(n), 0.0),
        std::vector<double>(static_cast<size_t>(n), 0.0), std::vector<int>(static_cast<size_t>(n))};
    for (int v = 0; v < n; ++v) st.origin[static_cast<size_t>(v)] = v;
  }
  for (int v : region) allowed[static_cast<size_t>(v)] = 1;
  auto may = [&](int v) { return region.empty() || allowed[static_cast<size_t>(v)]; };
  std::vector<int> ring, band_list;
  auto consider = [&](int v) {
    for (int w : topo.vertex_neighbors(v))
      if (labels[static_cast<size_t>(w)] != labels[static_cast<size_t>(v)]) {
        band[static_cast<size_t>(v)] = 1;
        ring.push_back(v);
        band_list.push_back(v);
        return;
      }
  };
  if (region.empty())
    for (int v = 0; v < n; ++v) consider(v);
  else
    for (int v : region) consider(v);
  for (int r = 1; r < options.band_rings; ++r) {
    std::vector<int> next;
    for (int v : ring)
      for (int w : topo.vertex_neighbors(v))
        if (!band[static_cast<size_t>(w)] && may(w)) {
          band[static_cast<size_t>(w)] = 1;
          next.push_back(w);
          band_list.push_back(w);
        }
    ring.swap(next);
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) band[static_cast<size_t>(s.vertex)] = 0;
  std::erase_if(band_list, [&](int v) { return !band[static_cast<size_t>(v)]; });
  // The flood starts from the band's neighbours, at level 0 from themselves.
  for (int v : band_list) {
    st.labels[static_cast<size_t>(v)] = labels[static_cast<size_t>(v)];
    for (int w : topo.vertex_neighbors(v)) st.labels[static_cast<size_t>(w)] = labels[static_cast<size_t>(w)];
  }
  GrowingOptions o = growing;
  o.tooth_free_radius = 0;
  o.tooth_radius = std::numeric_limits<double>::infinity();
  regrow_regions(mesh, topo, barrier, {}, band, band_list, st, o);
  // A thin tooth that is all band can be flooded from its edges: such a tooth (left with less than
  // `min_kept` of its vertices) keeps its outline as it was.
  int top = 0;
  for (int l : labels) top = std::max(top, l);
  std::vector<std::pair<int, int>> count(static_cast<size_t>(top) + 1);  // label -> (before, after)
  for (int l : labels)
    if (l > 0) ++count[static_cast<size_t>(l)].first, ++count[static_cast<size_t>(l)].second;
  for (int v : band_list) {
    int& after = st.labels[static_cast<size_t>(v)];
    if (after < 0) after = labels[static_cast<size_t>(v)];
    const int before = labels[static_cast<size_t>(v)];
    if (before > 0) --count[static_cast<size_t>(before)].second;
    if (after > 0) ++count[static_cast<size_t>(after)].second;
  }
  auto shrunk = [&](int l) {
    return l > 0 &&
           count[static_cast<size_t>(l)].second < options.min_kept * count[static_cast<size_t>(l)].first;
  };
  for (int v : band_list) {
    const int before = labels[static_cast<size_t>(v)], after = st.labels[static_cast<size_t>(v)];
    if (!shrunk(before) && !shrunk(after)) labels[static_cast<size_t>(v)] = after;
  }
  for (int v : band_list) {
    band[static_cast<size_t>(v)] = 0;
    st.level[static_cast<size_t>(v)] = st.dist[static_cast<size_t>(v)] = 0;
    st.origin[static_cast<size_t>(v)] = v;
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) band[static_cast<size_t>(s.vertex)] = 0;
  for (int v : region) allowed[static_cast<size_t>(v)] = 0;
}

namespace {

// Fans of label `t`'s faces around v (faces all of whose vertices carry t, joined across the edges at v):
// 0 = a spur, 1 = clean, 2+ = a pinch.
int face_fans(const Mesh& mesh, const MeshTopology& topo, const std::vector<int>& labels, int v, int t) {
  const auto faces = topo.vertex_faces(v);
  std::array<int, 64> in{};
  int k = 0;
  for (int f : faces) {
    const auto& fv = mesh.faces[static_cast<size_t>(f)];
    if (labels[static_cast<size_t>(fv[0])] == t && labels[static_cast<size_t>(fv[1])] == t &&
        labels[static_cast<size_t>(fv[2])] == t && k < 64)
      in[static_cast<size_t>(k++)] = f;
  }
  if (k <= 1) return k;
  // Union-find over the t-faces at v: two are joined when they share an edge (two vertices).
  std::array<int, 64> parent{};
  for (int i = 0; i < k; ++i) parent[static_cast<size_t>(i)] = i;
  auto root = [&](int i) {
    while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)];
    return i;
  };
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) {
      const auto& a = mesh.faces[static_cast<size_t>(in[static_cast<size_t>(i)])];
      const auto& b = mesh.faces[static_cast<size_t>(in[static_cast<size_t>(j)])];
      int shared = 0;
      for (int x : a)
        for (int y : b) shared += x == y;
      if (shared == 2) parent[static_cast<size_t>(root(i))] = root(j);
    }
  int fans = 0;
  for (int i = 0; i < k; ++i) fans += root(i) == i;
  return fans;
}

}  // namespace

int tidy_outlines(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                  std::vector<int>& labels, std::span<const int> region) {
  const int n = topo.num_vertices();
  thread_local std::vector<char> is_seed, queued;  // per thread, all zero between calls
  thread_local std::vector<int> seed_label;        // per thread, all -1 between calls
  if (is_seed.size() != static_cast<size_t>(n)) {
    is_seed.assign(static_cast<size_t>(n), 0);
    queued.assign(static_cast<size_t>(n), 0);
    seed_label.assign(static_cast<size_t>(n), -1);
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) {
      is_seed[static_cast<size_t>(s.vertex)] = 1;
      seed_label[static_cast<size_t>(s.vertex)] = s.label;
    }
  // Spurs and pinches lie on outlines: only the vertices with a neighbour of another label are checked.
  std::vector<int> work;
  auto on_outline = [&](int v) {
    for (int w : topo.vertex_neighbors(v))
      if (labels[static_cast<size_t>(w)] != labels[static_cast<size_t>(v)]) return true;
    return false;
  };
  if (region.empty()) {
    for (int v = 0; v < n; ++v)
      if (on_outline(v)) work.push_back(v);
  } else {
    for (int v : region)
      if (on_outline(v)) work.push_back(v);
  }
  for (int v : work) queued[static_cast<size_t>(v)] = 1;
  int changed = 0;
  std::map<int, int> count;
  while (!work.empty() && changed < 4 * n) {
    const int v = work.back();
    work.pop_back();
    queued[static_cast<size_t>(v)] = 0;
    const int t = labels[static_cast<size_t>(v)];
    if (t <= 0 || is_seed[static_cast<size_t>(v)] || face_fans(mesh, topo, labels, v, t) == 1) continue;
    count.clear();
    for (int w : topo.vertex_neighbors(v))
      if (labels[static_cast<size_t>(w)] != t) ++count[labels[static_cast<size_t>(w)]];
    int best = t, top = 0;
    for (const auto& [l, c] : count)
      if (c > top) top = c, best = l;
    if (best == t) continue;
    labels[static_cast<size_t>(v)] = best;
    ++changed;
    for (int w : topo.vertex_neighbors(v))
      if (!queued[static_cast<size_t>(w)]) {
        queued[static_cast<size_t>(w)] = 1;
        work.push_back(w);
      }
  }
  for (int v : work) queued[static_cast<size_t>(v)] = 0;
  if (changed > 0) {
    for (int round = 0; round < 2; ++round) {
      const bool again = region.empty()
                             ? reassign_islands(topo, seeds, labels)
                             : reassign_islands_near(topo, seeds, seed_label, labels, region, &mesh);
      if (!again) break;
    }
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) {
      is_seed[static_cast<size_t>(s.vertex)] = 0;
      seed_label[static_cast<size_t>(s.vertex)] = -1;
    }
  return changed;
}

OutlineReport outline_report(const Mesh& mesh, const MeshTopology& topo, std::span<const int> labels,
                             int label) {
  OutlineReport r;
  const int n = topo.num_vertices();
  auto is_in = [&](int v) { return labels[static_cast<size_t>(v)] == label; };
  std::vector<char> in_face(static_cast<size_t>(n), 0);
  std::vector<char> face_in(mesh.faces.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& fv = mesh.faces[f];
    if (!is_in(fv[0]) || !is_in(fv[1]) || !is_in(fv[2])) continue;
    face_in[f] = 1;
    for (int v : fv) in_face[static_cast<size_t>(v)] = 1;
  }
  // Outline edges and their vertices' degrees; loops = pieces of the outline-edge graph (union-find).
  std::vector<int> degree(static_cast<size_t>(n), 0), parent(static_cast<size_t>(n), -1);
  auto root = [&](int v) {
    while (parent[static_cast<size_t>(v)] != v)
      v = parent[static_cast<size_t>(v)] = parent[static_cast<size_t>(parent[static_cast<size_t>(v)])];
    return v;
  };
  for (int e = 0; e < topo.num_edges(); ++e) {
    int inside = 0;
    for (int f : topo.edge_faces(e)) inside += face_in[static_cast<size_t>(f)];
    if (inside != 1) continue;
    ++r.length;
    const auto ev = topo.edge_vertices(e);
    for (int v : ev) {
      ++degree[static_cast<size_t>(v)];
      if (parent[static_cast<size_t>(v)] < 0) parent[static_cast<size_t>(v)] = v;
    }
    const int a = root(ev[0]), b = root(ev[1]);
    if (a != b) parent[static_cast<size_t>(a)] = b;
  }
  // A piece of outline made of scan-border edges only is a hole of the scan, not of the tooth.
  std::vector<char> cuts(static_cast<size_t>(n), 0);
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (topo.is_boundary_edge(e)) continue;
    int inside = 0;
    for (int f : topo.edge_faces(e)) inside += face_in[static_cast<size_t>(f)];
    if (inside == 1) cuts[static_cast<size_t>(root(topo.edge_vertices(e)[0]))] = 1;
  }
  for (int v = 0; v < n; ++v) {
    if (parent[static_cast<size_t>(v)] == v) ++(cuts[static_cast<size_t>(v)] ? r.loops : r.scan_holes);
    if (degree[static_cast<size_t>(v)] > 2) ++r.pinches;
    if (is_in(v) && !in_face[static_cast<size_t>(v)]) ++r.spurs;
  }
  std::vector<char> seen(static_cast<size_t>(n), 0);
  std::vector<int> stack;
  for (int s = 0; s < n; ++s) {
    if (!is_in(s) || seen[static_cast<size_t>(s)]) continue;
    ++r.pieces;
    stack.assign(1, s);
    seen[static_cast<size_t>(s)] = 1;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : topo.vertex_neighbors(v))
        if (is_in(w) && !seen[static_cast<size_t>(w)]) {
          seen[static_cast<size_t>(w)] = 1;
          stack.push_back(w);
        }
    }
  }
  return r;
}

}  // namespace orthoset
