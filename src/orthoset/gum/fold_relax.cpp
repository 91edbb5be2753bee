#include "orthoset/gum/fold_relax.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <tuple>
#include <utility>

#include "orthoset/collision/triangle_pair.hpp"
#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

// The bit of tooth t in a 64-bit tooth mask (every bit beyond 64 teeth, which GumMorph refuses anyway).
std::uint64_t tooth_bit(size_t t) {
  return t < 64 ? std::uint64_t{1} << t : ~std::uint64_t{0};
}

Vec3 raw_normal(std::span<const Vec3> p, const Face& f) {
  return (p[static_cast<size_t>(f[1])] - p[static_cast<size_t>(f[0])])
      .cross(p[static_cast<size_t>(f[2])] - p[static_cast<size_t>(f[0])]);
}

// Sum over the teeth of the gradient (1/mm) over the face of each tooth's translation weight w_T = g_T[3]
// (tooth vertices: 1 for their own tooth, fixed vertices 0), interpolated linearly across the face.
// `far` gets the largest distance (mm) from the face's centroid to the margin centre of such a tooth.
double weight_gradient_sum(const Mesh& arch, const ArchParts& parts, const GumWeights& w,
                           const std::vector<int>& row, const std::vector<Vec3>& centre, const Face& f,
                           double& far, std::uint64_t& mask) {
  std::array<int, 12> teeth{};
  int nt = 0;
  auto weight = [&](int v, int t) {
    const auto vi = static_cast<size_t>(v);
    if (parts.vertex_tooth[vi] >= 0) return parts.vertex_tooth[vi] == t ? 1.0 : 0.0;
    if (const int i = row[vi]; i >= 0) {
      for (int k = w.offsets[static_cast<size_t>(i)]; k < w.offsets[static_cast<size_t>(i) + 1]; ++k)
        if (w.tooth[static_cast<size_t>(k)] == t) return double{w.g[static_cast<size_t>(k)][3]};
    }
    return 0.0;
  };
  auto note = [&](int t) {
    for (int i = 0; i < nt; ++i)
      if (teeth[static_cast<size_t>(i)] == t) return;
    if (nt < static_cast<int>(teeth.size())) teeth[static_cast<size_t>(nt++)] = t;
  };
  for (int v : f) {
    const auto vi = static_cast<size_t>(v);
    if (parts.vertex_tooth[vi] >= 0) note(parts.vertex_tooth[vi]);
    if (const int i = row[vi]; i >= 0) {
      for (int k = w.offsets[static_cast<size_t>(i)]; k < w.offsets[static_cast<size_t>(i) + 1]; ++k)
        note(w.tooth[static_cast<size_t>(k)]);
    }
  }
  const Vec3& p0 = arch.positions[static_cast<size_t>(f[0])];
  const Vec3& p1 = arch.positions[static_cast<size_t>(f[1])];
  const Vec3& p2 = arch.positions[static_cast<size_t>(f[2])];
  const Vec3 n = (p1 - p0).cross(p2 - p0);
  const double a2 = n.squaredNorm();
  if (!(a2 > 1e-24)) return 0.0;
  double sum = 0.0;
  far = 0.0;
  const Vec3 c = (p0 + p1 + p2) / 3.0;
  for (int i = 0; i < nt; ++i) {
    const int t = teeth[static_cast<size_t>(i)];
    mask |= tooth_bit(static_cast<size_t>(t));
    far = std::max(far, (c - centre[static_cast<size_t>(t)]).norm());
    const Vec3 g = (weight(f[0], t) * n.cross(p2 - p1) + weight(f[1], t) * n.cross(p0 - p2) +
                    weight(f[2], t) * n.cross(p1 - p0)) /
                   a2;
    sum += g.norm();
  }
  return sum;
}

}  // namespace

FoldRelaxer::FoldRelaxer(const Mesh& arch, const ArchParts& parts, const GumWeights& weights,
                         const FoldRelaxOptions& options)
    : options_(options), faces_(arch.faces) {
  if (parts.vertex_tooth.size() != arch.positions.size() || parts.face_label.size() != arch.faces.size()) {
    throw InvalidInput("fold relaxation: the segmentation does not belong to this arch");
  }
  if (!(options.min_area >= 0.0) || !(options.squeezed_min_area >= 0.0) || options.iterations < 1 ||
      options.max_rounds < 1 || !(options.watch_safety > 0.0) || !(options.far_watch_safety >= 0.0) ||
      options.max_untangle_vertices < 0 || options.untangle_passes < 0 || options.untangle_projections < 0 ||
      !(options.separation_gap >= 0.0) || options.max_untangle_updates < 0) {
    throw InvalidInput(
        "fold relaxation: areas must be >= 0, iterations and rounds >= 1, watch_safety > 0, far_watch_safety "
        ">= 0, max_untangle_vertices, untangle_passes, untangle_projections, separation_gap and "
        "max_untangle_updates >= 0");
  }
  const size_t n = arch.positions.size();
  std::vector<char> storage;
  const std::span<const char> flags = detail::border_flags_or_computed(arch, options.border_flags, storage);
  options_.border_flags = {};  // not kept: only valid during the construction
  std::vector<int> row(n, -1);
  for (size_t i = 0; i < weights.vertex.size(); ++i) {
    const int v = weights.vertex[i];
    if (v < 0 || static_cast<size_t>(v) >= n)
      throw InvalidInput("fold relaxation: weights name a vertex out of range");
    row[static_cast<size_t>(v)] = static_cast<int>(i);
  }
  movable_.assign(n, 0);
  for (size_t v = 0; v < n; ++v) movable_[v] = row[v] >= 0 && flags[v] == 0 && parts.vertex_tooth[v] < 0;
  // Per tooth: its margin's centre.
  const size_t nt = parts.teeth.size();
  centre_.assign(nt, Vec3::Zero());
  for (size_t t = 0; t < nt; ++t) {
    for (int v : parts.teeth[t].margin) centre_[t] += arch.positions[static_cast<size_t>(v)];
    if (!parts.teeth[t].margin.empty()) centre_[t] /= static_cast<double>(parts.teeth[t].margin.size());
  }
  std::vector<Vec3> fixed_border;
  for (size_t v = 0; v < n; ++v) {
    if (flags[v] == 1 && row[v] < 0) fixed_border.push_back(arch.positions[v]);
  }
  const double watch = options.watch_distance;
  const detail::PointGrid border_grid(std::move(fixed_border), watch > 0.0 ? watch : 1.0);
  std::vector<char> near_border(n, 0);
  for (size_t v = 0; v < n; ++v) {
    near_border[v] = movable_[v] && (!(watch > 0.0) || border_grid.any_within(arch.positions[v]));
    // (watch_distance <= 0: every movable vertex counts as near)
  }
  std::vector<std::uint64_t> release_mask(n, 0);  // per vertex: the teeth whose border release moves it
  if (weights.has_release()) {
    for (size_t t = 0; t + 1 < weights.release_offsets.size(); ++t) {
      for (int k = weights.release_offsets[t]; k < weights.release_offsets[t + 1]; ++k)
        release_mask[static_cast<size_t>(weights.release_vertex[static_cast<size_t>(k)])] |= tooth_bit(t);
    }
  }
  rest_normal_.assign(faces_.size(), Vec3::Zero());
  vf_offset_.assign(n + 1, 0);
  vv_offset_.assign(n + 1, 0);
  for (size_t f = 0; f < faces_.size(); ++f) {
    const Face& fc = faces_[f];
    bool near = false, any = false;
    for (int v : fc) {
      if (!movable_[static_cast<size_t>(v)]) continue;
      any = true;
      ++vf_offset_[static_cast<size_t>(v) + 1];
      vv_offset_[static_cast<size_t>(v) + 1] += 2;
      near = near || near_border[static_cast<size_t>(v)];
    }
    if (parts.face_label[f] != 0) continue;
    rest_normal_[f] = raw_normal(arch.positions, fc);
    // Near a fixed border the fold bound is divided by watch_safety, elsewhere by far_watch_safety (0: not
    // watched there): stored in the face's risk, so the per-update test is G' (a + b r) >= 1 - b.
    const double safety = near ? options.watch_safety : options.far_watch_safety;
    if (!any || !(safety > 0.0)) continue;
    double far = 0.0;
    std::uint64_t mask = 0;  // the teeth whose motion moves the face: its weights' and its release's
    const double g = weight_gradient_sum(arch, parts, weights, row, centre_, fc, far, mask);
    for (int v : fc) mask |= release_mask[static_cast<size_t>(v)];
    if (!(g >= options.watch_gradient)) continue;
    watched_.push_back(static_cast<int>(f));
    const Vec3 nr = rest_normal_[f].normalized();
    watched_teeth_.push_back(mask);
    watched_data_.push_back(
        {fc,
         {static_cast<float>(nr.x()), static_cast<float>(nr.y()), static_cast<float>(nr.z())},
         static_cast<float>(g * safety),
         static_cast<float>(far)});
  }
  for (size_t v = 0; v < n; ++v) {
    vf_offset_[v + 1] += vf_offset_[v];
    vv_offset_[v + 1] += vv_offset_[v];
  }
  // Faces and neighbours (with repeats, then made unique per vertex) of the movable vertices. A movable
  // vertex is a gum vertex, so all its faces are gum faces.
  vf_.assign(static_cast<size_t>(vf_offset_[n]), -1);
  vv_.assign(static_cast<size_t>(vv_offset_[n]), -1);
  {
    std::vector<int> nf(vf_offset_.begin(), vf_offset_.end() - 1),
        nv(vv_offset_.begin(), vv_offset_.end() - 1);
    for (size_t f = 0; f < faces_.size(); ++f) {
      const Face& fc = faces_[f];
      for (size_t k = 0; k < 3; ++k) {
        const auto v = static_cast<size_t>(fc[k]);
        if (!movable_[v]) continue;
        vf_[static_cast<size_t>(nf[v]++)] = static_cast<int>(f);
        vv_[static_cast<size_t>(nv[v]++)] = fc[(k + 1) % 3];
        vv_[static_cast<size_t>(nv[v]++)] = fc[(k + 2) % 3];
      }
    }
  }
  {
    size_t out = 0;
    int begin = 0;
    for (size_t v = 0; v < n; ++v) {
      const auto b = vv_.begin() + begin, e = vv_.begin() + vv_offset_[v + 1];
      std::sort(b, e);
      const auto last = std::unique(b, e);
      begin = vv_offset_[v + 1];
      vv_offset_[v] = static_cast<int>(out);
      for (auto it = b; it != last; ++it) vv_[out++] = *it;
    }
    vv_offset_[n] = static_cast<int>(out);
    vv_.resize(out);
  }
  // Scratch at its largest: every movable vertex, every face.
  // Blocks of watched faces (index order, so neighbours in space stay near in memory) with their largest G
  // and far: an update skips a block none of whose faces it could fold.
  for (size_t i = 0; i < watched_data_.size(); i += kBlock) {
    Block blk;
    for (size_t k = i; k < std::min(i + kBlock, watched_data_.size()); ++k) {
      blk.risk = std::max(blk.risk, watched_data_[k].risk);
      blk.far = std::max(blk.far, watched_data_[k].far);
      blk.teeth |= watched_teeth_[k];
    }
    blocks_.push_back(blk);
  }
  folded_.assign(watched_.size(), 0);
  region_.reserve(n);
  saved_.reserve(n);
  in_region_.assign(n, 0);
  face_mark_.assign(faces_.size(), 0);
  marked_faces_.reserve(faces_.size());
  near_cells_.reserve(faces_.size());
  crossing_.reserve(6 * faces_.size());
  relaxed_.reserve(static_cast<size_t>(std::max<long>(options.max_vertex_updates, 0)) + n);
  seeds_.reserve(6 * faces_.size());
  rest_ = arch.positions;
  push_.assign(n, Vec3::Zero());
  push_count_.assign(n, 0);
  pushed_.reserve(n);
  best_.reserve(n);
  touched_.reserve(n);
  touched_mark_.assign(n, 0);
  touched_saved_.reserve(n);
}

bool FoldRelaxer::flipped(std::span<const Vec3> p, int f) const noexcept {
  const auto fi = static_cast<size_t>(f);
  return rest_normal_[fi].dot(raw_normal(p, faces_[fi])) < 0.0;
}

// Moves free vertex v into the kernel of its faces: the positions where every face of v keeps its rest
// orientation with at least `min_area` of its rest area (a linear constraint per face: for the face (v, a, b)
// with rest unit normal n, n . ((a - v) x (b - v)) >= m  <=>  v . (n x (a - b)) <= n . (a x b) - m). Each
// step projects v onto the most violated constraint; the steps are orthogonal to the faces' normals, so the
// vertex slides along the surface.
void FoldRelaxer::fix_vertex(std::span<Vec3> p, int v, double min_area) const noexcept {
  const auto vi = static_cast<size_t>(v);
  for (int step = 0; step < 8; ++step) {
    double worst = 0.0;
    Vec3 move = Vec3::Zero();
    for (int k = vf_offset_[vi]; k < vf_offset_[vi + 1]; ++k) {
      const auto f = static_cast<size_t>(vf_[static_cast<size_t>(k)]);
      const Face& fc = faces_[f];
      size_t c = 0;
      while (fc[c] != v) ++c;
      const Vec3& a = p[static_cast<size_t>(fc[(c + 1) % 3])];
      const Vec3& b = p[static_cast<size_t>(fc[(c + 2) % 3])];
      const double area0 = rest_normal_[f].norm();
      if (!(area0 > 0.0)) continue;
      const Vec3 n = rest_normal_[f] / area0;
      const Vec3 g = n.cross(a - b);
      const double g2 = g.squaredNorm();
      if (!(g2 > 1e-20)) continue;
      const double violation = p[vi].dot(g) - (n.dot(a.cross(b)) - min_area * area0);
      if (violation <= 0.0) continue;
      const double distance = violation / std::sqrt(g2);
      if (distance > worst) worst = distance, move = -(violation / g2) * g;
    }
    if (worst == 0.0) return;
    p[vi] += 1.01 * move;
  }
}

// marked_faces_ = the faces of region_'s vertices, each once, with face_mark_ set (the caller clears both).
void FoldRelaxer::mark_patch_faces() noexcept {
  marked_faces_.clear();
  for (int v : region_) {
    const auto vi = static_cast<size_t>(v);
    for (int k = vf_offset_[vi]; k < vf_offset_[vi + 1]; ++k) {
      const int f = vf_[static_cast<size_t>(k)];
      if (face_mark_[static_cast<size_t>(f)]) continue;
      face_mark_[static_cast<size_t>(f)] = 1;
      marked_faces_.push_back(f);
    }
  }
}

// Gum face pairs of the patch (the faces of region_) that cross another face of the arch near it (within the
// patch's box grown by `margin` mm): faces sharing a corner are not tested. The faces near the patch are
// sorted into a grid of cells as large as the largest of their boxes (near_cells_), so each patch face only
// meets the faces of the 27 cells around its own. Uses near_cells_, crossing_ and face_mark_ (cleared on
// return). O(F + P log N) for P patch faces and N faces near them.
int FoldRelaxer::patch_intersections(std::span<const Vec3> p) noexcept {
  constexpr double margin = 0.5;  // mm
  Eigen::AlignedBox3d box;
  for (int v : region_) box.extend(p[static_cast<size_t>(v)]);
  if (box.isEmpty()) return 0;
  box.min().array() -= margin;
  box.max().array() += margin;
  auto face_box = [&](const Face& f) {
    Eigen::AlignedBox3d b;
    for (int v : f) b.extend(p[static_cast<size_t>(v)]);
    return b;
  };
  near_cells_.clear();
  crossing_.clear();
  double cell = 1e-6;  // mm
  for (size_t f = 0; f < faces_.size(); ++f) {
    const Eigen::AlignedBox3d fb = face_box(faces_[f]);
    if (!fb.intersects(box)) continue;
    cell = std::max(cell, fb.sizes().maxCoeff());
    near_cells_.emplace_back(0, static_cast<int>(f));  // within capacity: one per face
  }
  constexpr std::int64_t kCells = 1 << 20;  // per axis
  cell = std::max(cell, box.sizes().maxCoeff() / static_cast<double>(kCells - 2));
  auto cell_of = [&](const Vec3& x) {
    const Eigen::Array3d c = ((x - box.min()).array() / cell).floor();
    return Eigen::Array3i(std::clamp(static_cast<int>(c.x()), 0, static_cast<int>(kCells - 1)),
                          std::clamp(static_cast<int>(c.y()), 0, static_cast<int>(kCells - 1)),
                          std::clamp(static_cast<int>(c.z()), 0, static_cast<int>(kCells - 1)));
  };
  auto key = [&](int x, int y, int z) {
    return (static_cast<std::uint64_t>(x) << 40) | (static_cast<std::uint64_t>(y) << 20) |
           static_cast<std::uint64_t>(z);
  };
  for (auto& [k, f] : near_cells_) {
    const Eigen::Array3i c = cell_of(face_box(faces_[static_cast<size_t>(f)]).min());
    k = key(c.x(), c.y(), c.z());
  }
  std::sort(near_cells_.begin(), near_cells_.end());
  mark_patch_faces();
  int count = 0;
  for (int a : marked_faces_) {
    const Face& fa = faces_[static_cast<size_t>(a)];
    const Eigen::AlignedBox3d ba = face_box(fa);
    const Triangle ta{p[static_cast<size_t>(fa[0])], p[static_cast<size_t>(fa[1])],
                      p[static_cast<size_t>(fa[2])]};
    // A face whose box meets ba has its box's lowest corner in a cell from one below ba's lowest to ba's
    // highest.
    const Eigen::Array3i lo = cell_of(ba.min()) - 1, hi = cell_of(ba.max());
    for (int x = std::max(lo.x(), 0); x <= hi.x(); ++x) {
      for (int y = std::max(lo.y(), 0); y <= hi.y(); ++y) {
        for (int z = std::max(lo.z(), 0); z <= hi.z(); ++z) {
          const std::uint64_t k = key(x, y, z);
          auto it =
              std::lower_bound(near_cells_.begin(), near_cells_.end(), std::pair<std::uint64_t, int>(k, -1));
          for (; it != near_cells_.end() && it->first == k; ++it) {
            const int b = it->second;
            if (b == a || (face_mark_[static_cast<size_t>(b)] && b < a)) continue;  // a patch pair once
            const Face& fb = faces_[static_cast<size_t>(b)];
            if (std::find_first_of(fa.begin(), fa.end(), fb.begin(), fb.end()) != fa.end()) continue;
            if (!face_box(fb).intersects(ba)) continue;
            const Triangle tb{p[static_cast<size_t>(fb[0])], p[static_cast<size_t>(fb[1])],
                              p[static_cast<size_t>(fb[2])]};
            if (!triangles_intersect(ta, tb)) continue;
            ++count;
            if (crossing_.size() + 6 > crossing_.capacity()) continue;  // enough seeds; never allocates
            for (int v : fa) crossing_.push_back(v);
            for (int v : fb) crossing_.push_back(v);
          }
        }
      }
    }
  }
  for (int f : marked_faces_) face_mark_[static_cast<size_t>(f)] = 0;
  marked_faces_.clear();
  return count;
}

// Pushes the faces of each crossing pair that patch_intersections finds (crossing_: 6 corners a pair) apart:
// of the two planes, the one that needs the smaller shift, the other face moved along its normal until all
// its corners lie separation_gap on the side of it that the face had at rest; half the shift to each face
// when both have patch vertices (only those move). A vertex in several pairs takes the mean of its pushes.
void FoldRelaxer::push_apart(std::span<Vec3> p) noexcept {
  patch_intersections(p);
  const std::span<const Vec3> rest(rest_), now(p);
  auto corner = [](std::span<const Vec3> x, const int* f, int i) -> const Vec3& {
    return x[static_cast<size_t>(f[i])];
  };
  auto centroid = [&](std::span<const Vec3> x, const int* f) -> Vec3 {
    return (corner(x, f, 0) + corner(x, f, 1) + corner(x, f, 2)) / 3.0;
  };
  auto unit_normal = [&](std::span<const Vec3> x, const int* f) -> Vec3 {
    return (corner(x, f, 1) - corner(x, f, 0)).cross(corner(x, f, 2) - corner(x, f, 0)).normalized();
  };
  auto add_push = [&](int v, const Vec3& d) {
    const auto vi = static_cast<size_t>(v);
    if (!in_region_[vi]) return;
    if (push_count_[vi]++ == 0) {
      pushed_.push_back(v);  // within capacity: one per vertex
      push_[vi] = Vec3::Zero();
    }
    push_[vi] += d;
  };
  for (size_t k = 0; k + 6 <= crossing_.size(); k += 6) {
    const int* pair[2] = {&crossing_[k], &crossing_[k + 3]};
    double shift = 1e300;
    Vec3 direction = Vec3::Zero();
    int mover = 1;
    for (int side = 0; side < 2; ++side) {
      const int* plane = pair[side];
      const int* face = pair[1 - side];
      const double s =
          unit_normal(rest, plane).dot(centroid(rest, face) - centroid(rest, plane)) >= 0 ? 1.0 : -1.0;
      const Vec3 n = s * unit_normal(now, plane), o = centroid(now, plane);
      double need = 0.0;
      for (int i = 0; i < 3; ++i)
        need = std::max(need, options_.separation_gap - n.dot(corner(now, face, i) - o));
      if (need < shift) shift = need, direction = n, mover = 1 - side;
    }
    int inside[2] = {0, 0};
    for (int f = 0; f < 2; ++f) {
      for (int i = 0; i < 3; ++i) inside[f] += in_region_[static_cast<size_t>(pair[f][i])];
    }
    if (inside[0] + inside[1] == 0 || !(shift > 0.0) || !std::isfinite(shift)) continue;
    const double share = inside[mover] == 0 ? 0.0 : inside[1 - mover] == 0 ? 1.0 : 0.5;
    for (int i = 0; i < 3; ++i) {
      add_push(pair[mover][i], share * shift * direction);
      add_push(pair[1 - mover][i], -(1.0 - share) * shift * direction);
    }
  }
  for (int v : pushed_) {
    const auto vi = static_cast<size_t>(v);
    p[vi] += push_[vi] / push_count_[vi];
    push_count_[vi] = 0;
  }
  pushed_.clear();
}

bool FoldRelaxer::relax_patch(std::span<Vec3> positions, int seed, double min_area, long& budget,
                              std::span<const int> seed_vertices, PatchMode mode) noexcept {
  const std::span<const Vec3> p(positions);
  region_.clear();
  saved_.clear();
  auto add = [&](int v) {
    const auto vi = static_cast<size_t>(v);
    if (!movable_[vi] || in_region_[vi]) return;
    in_region_[vi] = 1;
    region_.push_back(v);
    saved_.push_back(positions[vi]);
  };
  if (!seed_vertices.empty()) {
    for (int v : seed_vertices) add(v);
  } else if (seed >= 0) {
    for (int v : faces_[static_cast<size_t>(seed)]) add(v);
  } else {  // every flipped checked face at once (as count_flipped found them)
    for (size_t i = 0; i < watched_.size(); ++i) {
      const int f = watched_[i];
      if (!folded_[i]) continue;
      for (int v : faces_[static_cast<size_t>(f)]) add(v);
    }
  }
  bool resolved = false;
  // kUntangle (untangle(): the sheets of a fold pushed over each other): each sweep first moves every patch
  // vertex halfway to its neighbours' mean, which irons the overlap out, the projection keeps the faces'
  // orientation, and the patch is resolved only once it crosses no face near it either.
  for (int round = 0; round < options_.max_rounds && !region_.empty() && budget > 0; ++round) {
    if (round > 0) {  // grow by one ring
      const size_t size = region_.size();
      for (size_t i = 0; i < size; ++i) {
        const auto v = static_cast<size_t>(region_[i]);
        for (int k = vv_offset_[v]; k < vv_offset_[v + 1]; ++k) add(vv_[static_cast<size_t>(k)]);
      }
    }
    const int iterations =
        mode == PatchMode::kSeparate ? std::max(options_.iterations / 2, 1) : options_.iterations;
    for (int it = 0; it < iterations && budget > 0; ++it) {
      if (mode == PatchMode::kSeparate) push_apart(positions);
      if (mode == PatchMode::kUntangle) {
        for (int v : region_) {
          const auto vi = static_cast<size_t>(v);
          Vec3 mean = Vec3::Zero();
          for (int k = vv_offset_[vi]; k < vv_offset_[vi + 1]; ++k)
            mean += positions[static_cast<size_t>(vv_[static_cast<size_t>(k)])];
          const int count = vv_offset_[vi + 1] - vv_offset_[vi];
          if (count > 0) positions[vi] = 0.5 * (positions[vi] + mean / count);
        }
      }
      for (int v : region_) fix_vertex(positions, v, min_area);
      budget -= static_cast<long>(region_.size());
    }
    if (mode != PatchMode::kUnflip) {  // closing projections: the state measured has no flip if it can
      for (int it = 0; it < options_.untangle_projections && budget > 0; ++it) {
        for (int v : region_) fix_vertex(positions, v, min_area);
        budget -= static_cast<long>(region_.size());
      }
    }
    // Faces of the patch still flipped.
    mark_patch_faces();
    int left = 0;
    for (int f : marked_faces_) left += flipped(p, f);
    for (int f : marked_faces_) face_mark_[static_cast<size_t>(f)] = 0;
    marked_faces_.clear();
    if (left == 0 && mode != PatchMode::kUnflip) {
      const int crossings = patch_intersections(p);
      if (crossings < best_count_) {  // the best round of the pass so far
        best_count_ = crossings;
        best_.clear();
        for (int v : region_) best_.push_back(positions[static_cast<size_t>(v)]);  // within capacity
      }
      if (crossings > 0) left = 1;
    }
    if (left == 0) {
      resolved = true;
      break;
    }
  }
  // A fold the relaxation could not undo (the margin passes the border: no surface avoids it) is left as the
  // morph made it: pushing its vertices further only tangles the gum more.
  if (!resolved) {
    for (size_t i = 0; i < region_.size(); ++i) positions[static_cast<size_t>(region_[i])] = saved_[i];
    // An untangle pass keeps its best round (region_ then was a prefix of region_ now).
    for (size_t i = 0; i < best_.size(); ++i) positions[static_cast<size_t>(region_[i])] = best_[i];
  }
  if (mode != PatchMode::kUnflip) {  // the vertices this pass moved
    for (size_t i = 0, moved = resolved ? region_.size() : best_.size(); i < moved; ++i) {
      const auto vi = static_cast<size_t>(region_[i]);
      if (touched_mark_[vi]) continue;
      touched_mark_[vi] = 1;
      touched_.push_back(region_[i]);  // within capacity: one per vertex
      touched_saved_.push_back(saved_[i]);
    }
  }
  best_.clear();
  for (int v : region_) in_region_[static_cast<size_t>(v)] = 0;
  return resolved;
}

// region_ = the free gum vertices of `vertices`, each once (within its capacity: one per vertex).
void FoldRelaxer::set_region(std::span<const int> vertices) noexcept {
  region_.clear();
  for (int v : vertices) {
    const auto vi = static_cast<size_t>(v);
    if (vi >= movable_.size() || !movable_[vi] || in_region_[vi]) continue;
    in_region_[vi] = 1;
    region_.push_back(v);
  }
  for (int v : region_) in_region_[static_cast<size_t>(v)] = 0;
}

int FoldRelaxer::untangle(std::span<const int> vertices, std::span<Vec3> positions) noexcept {
  if (positions.size() != movable_.size()) return 0;
  set_region(vertices);
  if (static_cast<long>(region_.size()) > options_.max_untangle_vertices) return -1;  // work bound: unchecked
  if (region_.empty()) return 0;
  int count = patch_intersections(positions);
  if (count == 0) return 0;
  for (int v : touched_) touched_mark_[static_cast<size_t>(v)] = 0;
  touched_.clear();
  touched_saved_.clear();
  for (int v : region_) {
    touched_mark_[static_cast<size_t>(v)] = 1;
    touched_.push_back(v);  // within capacity: one per vertex
    touched_saved_.push_back(positions[static_cast<size_t>(v)]);
  }
  seeds_.assign(crossing_.begin(), crossing_.end());  // within the capacity reserved: 6 per face pair
  // The line search: a pass is kept only where it leaves fewer crossings among the vertices moved so far.
  for (int pass = 0, stalled = 0; pass < options_.untangle_passes && stalled < 2; ++pass) {
    for (size_t i = 0; i < touched_.size(); ++i)
      touched_saved_[i] = positions[static_cast<size_t>(touched_[i])];
    best_count_ = count;
    long budget = options_.max_untangle_updates;
    relax_patch(positions, -1, options_.min_area, budget, seeds_,
                pass % 2 == 0 ? PatchMode::kUntangle : PatchMode::kSeparate);
    set_region(touched_);
    const int now = patch_intersections(positions);
    if (now == 0) return 0;
    if (now < count) {
      count = now;
      stalled = 0;
      seeds_.assign(crossing_.begin(), crossing_.end());
    } else {  // not kept
      for (size_t i = 0; i < touched_.size(); ++i)
        positions[static_cast<size_t>(touched_[i])] = touched_saved_[i];
      ++stalled;
    }
  }
  set_region(touched_);
  return patch_intersections(positions);
}

bool FoldRelaxer::risky(size_t i) const noexcept {
  const WatchedFace& w = watched_data_[i];
  return static_cast<double>(w.risk) * (shift_ + turn_ * static_cast<double>(w.far)) >= limit_;
}

bool FoldRelaxer::set_motions(std::span<const Eigen::Isometry3d> motions) noexcept {
  // A face folds only where the displacement's gradient reaches 1: |grad u| <= sum_T |d_T| |grad w_T| +
  // max_T |R_T - I|, and at a point x, |d_T(x)| <= |d_T(c_T)| + |R_T - I| |x - c_T| (c_T the margin centre).
  // With a the largest |d_T(c_T)| and b the largest |R_T - I| (2 sin(angle / 2)) over the moved teeth, a face
  // with gradient sum G and distance r to its teeth's centres can fold only if G (a + b r) >= 1 - b (checked
  // against (1 - b) / s, s the face's safety, watch_safety or far_watch_safety, stored in its risk: the
  // weights are only nearly a blend of w_T d_T).
  shift_ = 0.0;
  turn_ = 0.0;
  moved_ = 0;
  for (size_t t = 0; t < motions.size(); ++t) {
    const Eigen::Isometry3d& m = motions[t];
    if (!m.isApprox(Eigen::Isometry3d::Identity(), 1e-12)) moved_ |= tooth_bit(t);
    const double cos_angle = std::clamp((m.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
    shift_ = std::max(shift_, (m * centre_[t] - centre_[t]).norm());
    turn_ = std::max(turn_, 2.0 * std::sin(std::acos(cos_angle) / 2.0));
  }
  limit_ = std::max(1.0 - turn_, 0.0);  // the faces' safety is in their risk
  return shift_ > 0.0 || turn_ > 0.0;
}

size_t FoldRelaxer::faces_to_check(std::span<const Eigen::Isometry3d> motions) noexcept {
  if (motions.size() != centre_.size() || !set_motions(motions)) return 0;
  size_t count = 0;
  for (size_t i = 0; i < watched_.size(); ++i) count += risky(i);
  return count;
}

std::pair<int, int> FoldRelaxer::count_flipped(std::span<const Vec3> p) noexcept {
  using Counts = std::pair<int, int>;  // checked, flipped
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, blocks_.size(), 16), Counts{0, 0},
      [&](const tbb::blocked_range<size_t>& range, Counts c) {
        for (size_t b = range.begin(); b != range.end(); ++b) {
          const size_t begin = b * kBlock, end = std::min(begin + kBlock, watched_data_.size());
          const Block& blk = blocks_[b];
          if ((blk.teeth & moved_) == 0 ||
              static_cast<double>(blk.risk) * (shift_ + turn_ * static_cast<double>(blk.far)) < limit_) {
            std::fill(folded_.begin() + static_cast<std::ptrdiff_t>(begin),
                      folded_.begin() + static_cast<std::ptrdiff_t>(end), 0);
            continue;
          }
          for (size_t i = begin; i != end; ++i) {
            if (!risky(i)) {
              folded_[i] = 0;
              continue;
            }
            const WatchedFace& w = watched_data_[i];
            const Vec3& a = p[static_cast<size_t>(w.face[0])];
            const Vec3 n =
                (p[static_cast<size_t>(w.face[1])] - a).cross(p[static_cast<size_t>(w.face[2])] - a);
            const bool folded = n.x() * w.normal[0] + n.y() * w.normal[1] + n.z() * w.normal[2] < 0.0;
            ++c.first;
            c.second += folded;
            folded_[i] = folded;  // each i written by one task
          }
        }
        return c;
      },
      [](Counts x, Counts y) {
        return Counts{x.first + y.first, x.second + y.second};
      });
}

FoldRelaxResult FoldRelaxer::relax(std::span<const Eigen::Isometry3d> motions,
                                   std::span<Vec3> positions) noexcept {
  FoldRelaxResult r;
  if (positions.size() != movable_.size() || motions.size() != centre_.size() || !set_motions(motions))
    return r;
  std::tie(r.checked_faces, r.flipped_before) = count_flipped(positions);
  if (r.flipped_before == 0) return r;
  r.flipped_after = r.flipped_before;
  if (r.flipped_before > options_.max_flipped_faces) return r;  // a fold this large is not local: reported
  long budget = options_.max_vertex_updates;
  // All folds as one patch first (neighbouring folds relaxed together do not push into each other); where
  // that leaves a fold (a forced one, say), each flipped face's own patch, so the others are still undone.
  auto relax_with_areas = [&](int seed) {
    ++r.patches;
    for (const double area : {options_.min_area, options_.squeezed_min_area}) {
      if (relax_patch(positions, seed, area, budget)) {
        ++r.resolved;
        r.relaxed_vertices += static_cast<int>(region_.size());
        relaxed_.insert(relaxed_.end(), region_.begin(), region_.end());  // within capacity (see below)
        return true;
      }
    }
    return false;
  };
  relaxed_.clear();
  if (relax_with_areas(-1)) {
    r.flipped_after = 0;  // the patch held every flipped face and left none; nothing else moved
  } else {
    for (size_t i = 0; i < watched_.size() && budget > 0; ++i) {
      if (folded_[i] && flipped(positions, watched_[i])) relax_with_areas(watched_[i]);
    }
    r.flipped_after = count_flipped(positions).second;
  }
  // An unfolded patch can still cross the gum next to it (a fold's sheets pushed over each other, the middle
  // one turned back): untangled, once every patch is done (a patch can cross a fold that a later one undoes).
  // relaxed_ holds each vertex at most once per resolved patch: at most max_vertex_updates / iterations.
  if (!relaxed_.empty()) {
    const int flipped_now = r.flipped_after;
    const int left = untangle(relaxed_, positions);
    r.crossings_after = std::max(left, 0);
    r.crossings_unchecked = left < 0;
    if (left == 0 && flipped_now > 0) r.flipped_after = count_flipped(positions).second;
  }
  return r;
}

}  // namespace orthoset
