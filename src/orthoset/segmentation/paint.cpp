#include "orthoset/segmentation/paint.hpp"

#include <algorithm>
#include <limits>

namespace orthoset {

VertexGrid::VertexGrid(const std::vector<Vec3>& positions, double cell) {
  if (positions.empty()) return;
  Vec3 lo = positions[0], hi = positions[0];
  for (const Vec3& p : positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (!lo.allFinite() || !hi.allFinite()) return;  // no grid: queries find nothing, callers scan
  const Vec3 extent = hi - lo;
  if (!(cell > 0)) {
    // About 2 vertices per cell on a surface: cells of side s hold ~ area / s^2 of its vertices; the
    // area is taken as that of the box's two largest sides.
    double a = extent[0], b = extent[1], c = extent[2];
    if (a < b) std::swap(a, b);
    if (b < c) std::swap(b, c);
    if (a < b) std::swap(a, b);
    cell = std::max(0.5, std::sqrt(2.0 * std::max(a * b, 1e-12) / static_cast<double>(positions.size())));
  }
  // At most 16 cells per vertex (4096 at least): coarser cells for a box the surface fills thinly.
  const double most = std::max(4096.0, 16.0 * static_cast<double>(positions.size()));
  for (;;) {
    double cells = 1;
    for (int k = 0; k < 3; ++k) cells *= std::floor(extent[k] / cell) + 1;
    if (cells <= most) break;
    cell *= 2;
  }
  cell_ = cell;
  origin_ = lo;
  for (int k = 0; k < 3; ++k) size_[k] = static_cast<int>(std::floor(extent[k] / cell)) + 1;
  const size_t cells =
      static_cast<size_t>(size_[0]) * static_cast<size_t>(size_[1]) * static_cast<size_t>(size_[2]);
  std::vector<int> cell_of(positions.size());
  start_.assign(cells + 1, 0);
  for (size_t v = 0; v < positions.size(); ++v) {
    size_t c = 0;
    for (int k = 2; k >= 0; --k) {
      const int i = std::min(size_[k] - 1, static_cast<int>(std::floor((positions[v][k] - lo[k]) / cell)));
      c = c * static_cast<size_t>(size_[k]) + static_cast<size_t>(std::max(0, i));
    }
    cell_of[v] = static_cast<int>(c);
    ++start_[c + 1];
  }
  for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(positions.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (size_t v = 0; v < positions.size(); ++v)
    items_[static_cast<size_t>(fill[static_cast<size_t>(cell_of[v])]++)] = static_cast<int>(v);
}

std::vector<int> stroke_vertices(const Mesh& mesh, const MeshTopology& topo, const PaintStroke& stroke,
                                 const VertexGrid* grid) {
  if (mesh.positions.empty() || !(stroke.radius > 0)) return {};
  const double r2 = stroke.radius * stroke.radius;
  // The vertex nearest the centre (the smallest index of equal distances), if within the radius.
  int start = -1;
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](int v) {
    const double d = (mesh.positions[static_cast<size_t>(v)] - stroke.center).squaredNorm();
    if (d < best || (d == best && v < start)) best = d, start = v;
  };
  if (grid && !grid->empty()) {
    // Every vertex within the radius lies in the cells around it; the nearest, if that near, too.
    grid->for_each_in_box(stroke.center, stroke.radius, consider);
  } else {
    for (int v = 0; v < mesh.num_vertices(); ++v) consider(v);
  }
  std::vector<int> out;
  if (start < 0 || best > r2) return out;
  thread_local std::vector<char> seen;  // per thread, all zero between calls
  if (seen.size() != mesh.positions.size()) seen.assign(mesh.positions.size(), 0);
  std::vector<int> stack{start};
  seen[static_cast<size_t>(start)] = 1;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    out.push_back(v);
    for (int w : topo.vertex_neighbors(v))
      if (!seen[static_cast<size_t>(w)] &&
          (mesh.positions[static_cast<size_t>(w)] - stroke.center).squaredNorm() <= r2) {
        seen[static_cast<size_t>(w)] = 1;
        stack.push_back(w);
      }
  }
  for (int v : out) seen[static_cast<size_t>(v)] = 0;
  std::sort(out.begin(), out.end());
  return out;
}

void apply_strokes(const Mesh& mesh, const MeshTopology& topo, std::span<const PaintStroke> strokes,
                   std::vector<char>& feature) {
  for (const auto& s : strokes)
    for (int v : stroke_vertices(mesh, topo, s)) feature[static_cast<size_t>(v)] = s.mode == PaintMode::kAdd;
}

FeaturePainter::FeaturePainter(const Mesh& mesh, const MeshTopology& topo, std::vector<char> detected)
    : mesh_(mesh), topo_(topo), grid_(mesh.positions), region_(std::move(detected)) {
  region_.resize(mesh.positions.size(), 0);
  marks_.assign(mesh.positions.size(), 0);
}

std::vector<int> FeaturePainter::paint(const PaintStroke& stroke) {
  const char value = stroke.mode == PaintMode::kAdd;
  const signed char mark = stroke.mode == PaintMode::kAdd ? 1 : -1;
  Change c;
  for (int v : stroke_vertices(mesh_, topo_, stroke, &grid_)) {
    if (region_[static_cast<size_t>(v)] != value) {
      region_[static_cast<size_t>(v)] = value;
      c.vertices.push_back(v);
    }
    c.marks.emplace_back(v, marks_[static_cast<size_t>(v)]);
    marks_[static_cast<size_t>(v)] = mark;
  }
  strokes_.push_back(stroke);
  changes_.push_back(c);
  redo_.clear();
  return c.vertices;
}

bool FeaturePainter::undo(std::vector<int>* changed) {
  if (strokes_.empty()) return false;
  const Change& c = changes_.back();
  for (int v : c.vertices) region_[static_cast<size_t>(v)] = !region_[static_cast<size_t>(v)];
  for (const auto& [v, before] : c.marks) marks_[static_cast<size_t>(v)] = before;
  if (changed) *changed = c.vertices;
  redo_.push_back(strokes_.back());
  strokes_.pop_back();
  changes_.pop_back();
  return true;
}

bool FeaturePainter::redo(std::vector<int>* changed) {
  if (redo_.empty()) return false;
  const PaintStroke s = redo_.back();
  redo_.pop_back();
  std::vector<PaintStroke> keep = std::move(redo_);
  auto v = paint(s);
  redo_ = std::move(keep);
  if (changed) *changed = std::move(v);
  return true;
}

}  // namespace orthoset
