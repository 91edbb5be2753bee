// Puts a line of mesh vertices exactly on the boundary between classes of vertices, so that the boundary is
// defined at mesh resolution (synthetic labels: the gingival groove's deepest line, the contact line
// between two crowns).
//
// Each vertex has a class (>= 0; -1 = already on a line, left alone). Where an edge joins two classes
// a and b, `side(x, a, b)` (negative on a's side, positive on b's) is zero at one point of the edge
// (found by regula falsi on the straight edge, so the surface is not moved). An edge end within `snap` of
// its edge's length from that point moves there, along the edge (nearest first, if no face of it turns
// over or shrinks below `min_area`); the other crossing edges are split there, and the faces across them
// are re-triangulated. The vertices on the line then join edge paths along it. A manifold mesh stays
// manifold, a closed one closed, orientation is kept; the result depends only on the input (serial, in
// edge order). Cost O(V + F) plus the `side` evaluations (about 10 per crossing edge).
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct ClassLineOptions {
  double snap = 0.3;      ///< share of an edge's length: a nearer end moves onto the line, else it is split
  double min_area = 0.3;  ///< share of its area a face moved by a snap must keep
  double min_cos = 0.7;   ///< cosine of the largest turn of a face's normal a snap may cause
};

using ClassSide = std::function<double(const Vec3& x, int a, int b)>;

/// The vertices the pass put on a line (moved or new) and the two classes each separates.
struct ClassLines {
  std::vector<int> vertices;
  std::vector<std::array<int, 2>> classes;  ///< {class on the side(.) < 0 side, the other}
  int moved = 0;                            ///< of them, vertices moved onto the line
};

/// One pass over `mesh` (appends vertices, replaces split faces). `vertex_class` has one entry per vertex;
/// on return it has -1 for the line vertices, one entry per vertex. Throws InvalidInput on a size mismatch.
ClassLines split_along_class_lines(Mesh& mesh, std::vector<int>& vertex_class, const ClassSide& side,
                                   const ClassLineOptions& options = {});

/// Returns a point near x (on the surface) where side(., a, b) equals `value`.
using ClassRelocate = std::function<Vec3(const Vec3& x, int a, int b, double value)>;

/// The opposite of split_along_class_lines, for lines no vertex should lie on (so that every vertex is
/// clearly on one side): a vertex (class a >= 0) with an edge to class b whose crossing (linear in side's
/// values) lies nearer than `snap` of the edge's length moves to `relocate(x, a, b, value)`, value the side
/// value that puts the crossing at `snap` (in vertex order, from the current positions; moves that would
/// turn over or shrink a face, or move farther than `max_move` mm, are skipped). Returns the vertices moved.
int move_off_class_lines(Mesh& mesh, const std::vector<int>& vertex_class, const ClassSide& side,
                         const ClassRelocate& relocate, double max_move,
                         const ClassLineOptions& options = {});

/// Tangential relaxation (a smoother mesh around the lines): every vertex flagged in `movable` moves to the
/// mean of its neighbours projected into its tangent plane, then `to_surface(v, x)` puts it back on the
/// surface (and a line vertex on its line); the move is kept if `keeps(v, x)` (e.g. its class is unchanged)
/// and no face turns over or shrinks. Gauss-Seidel in vertex order, `iterations` sweeps. Returns the moves.
int relax_vertices(Mesh& mesh, const std::vector<char>& movable,
                   const std::function<Vec3(int v, const Vec3& x)>& to_surface,
                   const std::function<bool(int v, const Vec3& x)>& keeps, int iterations,
                   const ClassLineOptions& options = {});

}  // namespace orthoset
