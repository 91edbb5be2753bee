#include "orthoset/gum/fold_relax.hpp"

#include <algorithm>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

Vec3 raw_normal(std::span<const Vec3> p, const Face& f) {
  return (p[static_cast<size_t>(f[1])] - p[static_cast<size_t>(f[0])])
      .cross(p[static_cast<size_t>(f[2])] - p[static_cast<size_t>(f[0])]);
}

}  // namespace

FoldRelaxer::FoldRelaxer(const Mesh& arch, const ArchParts& parts, const GumWeights& weights,
                         const FoldRelaxOptions& options)
    : options_(options), faces_(arch.faces) {
  if (parts.vertex_tooth.size() != arch.positions.size() || parts.face_label.size() != arch.faces.size()) {
    throw InvalidInput("fold relaxation: the segmentation does not belong to this arch");
  }
  const size_t n = arch.positions.size();
  const std::vector<char> flags = detail::border_flags(arch);
  std::vector<char> is_free(n, 0);
  for (int v : weights.vertex) {
    if (v < 0 || static_cast<size_t>(v) >= n)
      throw InvalidInput("fold relaxation: weights name a vertex out of range");
    is_free[static_cast<size_t>(v)] = 1;
  }
  movable_.assign(n, 0);
  std::vector<Vec3> fixed_border;
  for (size_t v = 0; v < n; ++v) {
    movable_[v] = is_free[v] && flags[v] == 0 && parts.vertex_tooth[v] < 0;
    if (flags[v] == 1 && !is_free[v]) fixed_border.push_back(arch.positions[v]);
  }
  const double watch = options.watch_distance;
  const detail::PointGrid border_grid(std::move(fixed_border), watch > 0.0 ? watch : 1.0);
  rest_normal_.assign(faces_.size(), Vec3::Zero());
  std::vector<int> vf_count(n + 1, 0);
  for (size_t f = 0; f < faces_.size(); ++f) {
    if (parts.face_label[f] != 0) continue;
    const Face& fc = faces_[f];
    rest_normal_[f] = raw_normal(arch.positions, fc);
    bool watched = false;
    for (int v : fc) {
      if (!movable_[static_cast<size_t>(v)]) continue;
      ++vf_count[static_cast<size_t>(v)];
      watched = watched || !(watch > 0.0) || border_grid.any_within(arch.positions[static_cast<size_t>(v)]);
    }
    if (watched) watched_.push_back(static_cast<int>(f));
  }
  vf_offset_.assign(n + 1, 0);
  for (size_t v = 0; v < n; ++v) vf_offset_[v + 1] = vf_offset_[v] + vf_count[v];
  vf_.assign(static_cast<size_t>(vf_offset_[n]), -1);
  // Neighbours of the movable vertices over every face (tooth faces too: a margin vertex is a neighbour).
  std::vector<std::vector<int>> nbr(n);
  {
    std::vector<int> fill(vf_offset_.begin(), vf_offset_.end() - 1);
    for (size_t f = 0; f < faces_.size(); ++f) {
      const Face& fc = faces_[f];
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<size_t>(fc[static_cast<size_t>(k)]);
        if (!movable_[v]) continue;
        if (parts.face_label[f] == 0) vf_[static_cast<size_t>(fill[v]++)] = static_cast<int>(f);
        nbr[v].push_back(fc[static_cast<size_t>((k + 1) % 3)]);
        nbr[v].push_back(fc[static_cast<size_t>((k + 2) % 3)]);
      }
    }
  }
  vv_offset_.assign(n + 1, 0);
  for (size_t v = 0; v < n; ++v) {
    std::sort(nbr[v].begin(), nbr[v].end());
    nbr[v].erase(std::unique(nbr[v].begin(), nbr[v].end()), nbr[v].end());
    vv_offset_[v + 1] = vv_offset_[v] + static_cast<int>(nbr[v].size());
  }
  vv_.reserve(static_cast<size_t>(vv_offset_[n]));
  for (size_t v = 0; v < n; ++v) vv_.insert(vv_.end(), nbr[v].begin(), nbr[v].end());
  // Scratch at its largest: every movable vertex, every face.
  region_.reserve(n);
  saved_.reserve(n);
  in_region_.assign(n, 0);
  face_mark_.assign(faces_.size(), 0);
  marked_faces_.reserve(faces_.size());
}

bool FoldRelaxer::flipped(std::span<const Vec3> p, int f) const noexcept {
  const auto fi = static_cast<size_t>(f);
  return rest_normal_[fi].dot(raw_normal(p, faces_[fi])) < 0.0;
}

// Moves free vertex v into the kernel of its faces: the positions where every face of v keeps its rest
// orientation with at least min_area of its rest area (a linear constraint per face: for the face (v, a, b)
// with rest unit normal n, n . ((a - v) x (b - v)) >= m  <=>  v . (n x (a - b)) <= n . (a x b) - m). Each
// step projects v onto the most violated constraint; the steps are orthogonal to the faces' normals, so the
// vertex slides along the surface.
void FoldRelaxer::fix_vertex(std::span<Vec3> p, int v) const noexcept {
  const auto vi = static_cast<size_t>(v);
  for (int step = 0; step < 8; ++step) {
    double worst = 0.0;
    Vec3 move = Vec3::Zero();
    for (int k = vf_offset_[vi]; k < vf_offset_[vi + 1]; ++k) {
      const auto f = static_cast<size_t>(vf_[static_cast<size_t>(k)]);
      const Face& fc = faces_[f];
      int c = 0;
      while (fc[static_cast<size_t>(c)] != v) ++c;
      const Vec3& a = p[static_cast<size_t>(fc[static_cast<size_t>((c + 1) % 3)])];
      const Vec3& b = p[static_cast<size_t>(fc[static_cast<size_t>((c + 2) % 3)])];
      const double area0 = rest_normal_[f].norm();
      if (!(area0 > 0.0)) continue;
      const Vec3 n = rest_normal_[f] / area0;
      const Vec3 g = n.cross(a - b);
      const double g2 = g.squaredNorm();
      if (!(g2 > 1e-20)) continue;
      const double violation = p[vi].dot(g) - (n.dot(a.cross(b)) - options_.min_area * area0);
      if (violation <= 0.0) continue;
      const double distance = violation / std::sqrt(g2);
      if (distance > worst) worst = distance, move = -(violation / g2) * g;
    }
    if (worst == 0.0) return;
    p[vi] += 1.01 * move;
  }
}

FoldRelaxResult FoldRelaxer::relax(std::span<Vec3> positions) noexcept {
  FoldRelaxResult r;
  if (positions.size() != movable_.size()) return r;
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
  for (int f : watched_) {
    if (!flipped(p, f)) continue;
    ++r.flipped_before;
    for (int v : faces_[static_cast<size_t>(f)]) add(v);
  }
  if (r.flipped_before == 0) return r;
  int left = r.flipped_before;
  for (int round = 0; round < options_.max_rounds && left > 0; ++round) {
    ++r.rounds;
    if (round > 0) {  // grow by one ring
      const size_t size = region_.size();
      for (size_t i = 0; i < size; ++i) {
        const auto v = static_cast<size_t>(region_[i]);
        for (int k = vv_offset_[v]; k < vv_offset_[v + 1]; ++k) add(vv_[static_cast<size_t>(k)]);
      }
    }
    for (int it = 0; it < options_.iterations; ++it) {
      for (int v : region_) fix_vertex(positions, v);
    }
    // Faces of the patch still flipped.
    left = 0;
    for (int v : region_) {
      const auto vi = static_cast<size_t>(v);
      for (int k = vf_offset_[vi]; k < vf_offset_[vi + 1]; ++k) {
        const int f = vf_[static_cast<size_t>(k)];
        if (face_mark_[static_cast<size_t>(f)]) continue;
        face_mark_[static_cast<size_t>(f)] = 1;
        marked_faces_.push_back(f);
        left += flipped(p, f);
      }
    }
    for (int f : marked_faces_) face_mark_[static_cast<size_t>(f)] = 0;
    marked_faces_.clear();
  }
  r.relaxed_vertices = static_cast<int>(region_.size());
  for (int v : region_) in_region_[static_cast<size_t>(v)] = 0;
  // Flipped faces left: the patch's and the watched ones (counted once).
  for (int v : region_) {
    const auto vi = static_cast<size_t>(v);
    for (int k = vf_offset_[vi]; k < vf_offset_[vi + 1]; ++k) {
      const int f = vf_[static_cast<size_t>(k)];
      if (!face_mark_[static_cast<size_t>(f)])
        face_mark_[static_cast<size_t>(f)] = 1, marked_faces_.push_back(f);
    }
  }
  for (int f : watched_) {
    if (!face_mark_[static_cast<size_t>(f)])
      face_mark_[static_cast<size_t>(f)] = 1, marked_faces_.push_back(f);
  }
  for (int f : marked_faces_) {
    r.flipped_after += flipped(p, f);
    face_mark_[static_cast<size_t>(f)] = 0;
  }
  marked_faces_.clear();
  // A fold the relaxation could not undo (the margin passes the border: no surface avoids it) is left as the
  // morph made it: pushing its vertices further only tangles the gum more.
  if (r.flipped_after > 0 && options_.restore_unresolved) {
    for (size_t i = 0; i < region_.size(); ++i) positions[static_cast<size_t>(region_[i])] = saved_[i];
    r.flipped_after = r.flipped_before;
    r.relaxed_vertices = 0;
  }
  return r;
}

}  // namespace orthoset
