// The paint tool's library side: add or erase feature region with a round brush, every stroke recorded
// (so a case replays to the same result), with undo and redo.
//
// A stroke covers the vertices within `radius` (mm, Euclidean) of its centre that are connected to the
// vertex nearest the centre through vertices that are also within the radius — so a brush on one tooth
// never paints the neighbouring tooth across an air gap.
#pragma once

#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

enum class PaintMode { kAdd, kErase };

struct PaintStroke {
  Vec3 center = Vec3::Zero();  ///< mm, a point on (or near) the surface
  double radius = 1.0;         ///< mm
  PaintMode mode = PaintMode::kAdd;
  friend bool operator==(const PaintStroke&, const PaintStroke&) = default;
};

/// A uniform grid over a mesh's vertex positions, built once (O(V)), for ball queries that cost what the
/// ball holds instead of a pass over the mesh (a brush, the re-thinned ball, the re-flooded gingiva).
class VertexGrid {
 public:
  VertexGrid() = default;
  /// `cell`: mm; <= 0 picks one from the bounding box (about 2 vertices per cell on a scanned surface,
  /// at least 0.5 mm). Cells are made coarser until there are at most 16 per vertex (4096 at least).
  explicit VertexGrid(const std::vector<Vec3>& positions, double cell = 0);
  /// Calls f(v) for every vertex in the grid cells that meet the cube of half-width r (mm) around p: a
  /// superset of the vertices within r of p (the caller tests the distance), in no particular order.
  template <class F>
  void for_each_in_box(const Vec3& p, double r, F&& f) const {
    if (items_.empty() || !(r >= 0)) return;
    r += 1e-6 * (1.0 + r);  // a margin for rounding: a vertex within r of p is never left out
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      const double a = std::floor((p[k] - r - origin_[k]) / cell_),
                   b = std::floor((p[k] + r - origin_[k]) / cell_);
      if (!(b >= 0) || !(a < size_[k])) return;  // outside the grid (or NaN)
      lo[k] = a < 0 ? 0 : static_cast<int>(a);
      hi[k] = b >= size_[k] - 1 ? size_[k] - 1 : static_cast<int>(b);
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y) {
        const size_t row = (static_cast<size_t>(z) * static_cast<size_t>(size_[1]) + static_cast<size_t>(y)) *
                           static_cast<size_t>(size_[0]);
        const int from = start_[row + static_cast<size_t>(lo[0])],
                  to = start_[row + static_cast<size_t>(hi[0]) + 1];
        for (int i = from; i < to; ++i) f(items_[static_cast<size_t>(i)]);
      }
  }
  bool empty() const noexcept { return items_.empty(); }

 private:
  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1;
  int size_[3] = {0, 0, 0};
  std::vector<int>
      start_;  ///< per cell (x fastest), the first of its vertices in items_; one more at the end
  std::vector<int> items_;  ///< vertices by cell, ascending within a cell
};

/// Vertices a stroke covers (see above), ascending. Empty for an empty mesh or radius <= 0. With a `grid`
/// over the mesh's positions, the same vertices, found from the cells around the stroke.
std::vector<int> stroke_vertices(const Mesh& mesh, const MeshTopology& topo, const PaintStroke& stroke,
                                 const VertexGrid* grid = nullptr);

/// Applies strokes in order to a feature flag array (one per vertex).
void apply_strokes(const Mesh& mesh, const MeshTopology& topo, std::span<const PaintStroke> strokes,
                   std::vector<char>& feature);

/// A feature region under editing: the detected region plus the recorded strokes, with undo/redo.
class FeaturePainter {
 public:
  /// Keeps references to mesh and topo: they must outlive the painter.
  FeaturePainter(const Mesh& mesh, const MeshTopology& topo, std::vector<char> detected);

  /// Applies a stroke, records it, clears the redo list. Returns the vertices whose flag changed.
  std::vector<int> paint(const PaintStroke& stroke);
  /// Undoes the last stroke; false when there is none. `changed` receives the vertices that flipped.
  bool undo(std::vector<int>* changed = nullptr);
  bool redo(std::vector<int>* changed = nullptr);
  bool can_undo() const noexcept { return !strokes_.empty(); }
  bool can_redo() const noexcept { return !redo_.empty(); }

  const std::vector<char>& region() const noexcept { return region_; }
  /// Per vertex, what the user's strokes say of it (the last stroke covering it wins): +1 painted in (a
  /// groove the user drew or confirmed), -1 erased (the user says there is no groove), 0 untouched (the
  /// detection stands). ToothSegmenter makes painted vertices walls that even a seed's free radius
  /// respects and erased ones wall-free, so a stroke repairs what detection missed.
  const std::vector<signed char>& marks() const noexcept { return marks_; }
  /// The strokes now in effect, in order (what a case records).
  const std::vector<PaintStroke>& strokes() const noexcept { return strokes_; }
  /// The grid over the mesh's vertices that strokes are found in (for ball queries of the painter's owner).
  const VertexGrid& grid() const noexcept { return grid_; }

 private:
  struct Change {
    std::vector<int> vertices;                       ///< flipped by the stroke
    std::vector<std::pair<int, signed char>> marks;  ///< covered vertices and their mark before it
  };
  const Mesh& mesh_;
  const MeshTopology& topo_;
  VertexGrid grid_;
  std::vector<char> region_;
  std::vector<signed char> marks_;
  std::vector<PaintStroke> strokes_, redo_;
  std::vector<Change> changes_;
};

}  // namespace orthoset
