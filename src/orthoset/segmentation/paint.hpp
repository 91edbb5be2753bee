// The paint tool's library side: add or erase feature region with a round brush, every stroke recorded
// (so a case replays to the same result), with undo and redo.
//
// A stroke covers the vertices within `radius` (mm, Euclidean) of its centre that are connected to the
// vertex nearest the centre through vertices that are also within the radius — so a brush on one tooth
// never paints the neighbouring tooth across an air gap.
#pragma once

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

/// Vertices a stroke covers (see above), ascending. Empty for an empty mesh or radius <= 0.
std::vector<int> stroke_vertices(const Mesh& mesh, const MeshTopology& topo, const PaintStroke& stroke);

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

 private:
  struct Change {
    std::vector<int> vertices;                       ///< flipped by the stroke
    std::vector<std::pair<int, signed char>> marks;  ///< covered vertices and their mark before it
  };
  const Mesh& mesh_;
  const MeshTopology& topo_;
  std::vector<char> region_;
  std::vector<signed char> marks_;
  std::vector<PaintStroke> strokes_, redo_;
  std::vector<Change> changes_;
};

}  // namespace orthoset
