#include "orthoset/segmentation/paint.hpp"

#include <algorithm>
#include <limits>

namespace orthoset {

std::vector<int> stroke_vertices(const Mesh& mesh, const MeshTopology& topo, const PaintStroke& stroke) {
  if (mesh.positions.empty() || !(stroke.radius > 0)) return {};
  int start = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double d = (mesh.positions[static_cast<size_t>(v)] - stroke.center).squaredNorm();
    if (d < best) best = d, start = v;
  }
  const double r2 = stroke.radius * stroke.radius;
  std::vector<int> out;
  if (best > r2) return out;
  std::vector<char> seen(mesh.positions.size(), 0);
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
  std::sort(out.begin(), out.end());
  return out;
}

void apply_strokes(const Mesh& mesh, const MeshTopology& topo, std::span<const PaintStroke> strokes,
                   std::vector<char>& feature) {
  for (const auto& s : strokes)
    for (int v : stroke_vertices(mesh, topo, s)) feature[static_cast<size_t>(v)] = s.mode == PaintMode::kAdd;
}

FeaturePainter::FeaturePainter(const Mesh& mesh, const MeshTopology& topo, std::vector<char> detected)
    : mesh_(mesh), topo_(topo), region_(std::move(detected)) {
  region_.resize(mesh.positions.size(), 0);
  marks_.assign(mesh.positions.size(), 0);
}

std::vector<int> FeaturePainter::paint(const PaintStroke& stroke) {
  const char value = stroke.mode == PaintMode::kAdd;
  const signed char mark = stroke.mode == PaintMode::kAdd ? 1 : -1;
  Change c;
  for (int v : stroke_vertices(mesh_, topo_, stroke)) {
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
