// A flat base for printing or milling an open (intra-oral) arch (clinical-conventions.md: "Printed or
// milled models: solid, flat base, 13-19 mm high").
//
// Height: `height` is measured along the occlusal axis from the bottom plane up to the lowest point of
// the gingival margins (the crowns stand on 13-19 mm of gum and base). Gum reaching deeper than
// `clearance` above the bottom (a palate vault, the deep cut edge of a scan) is trimmed flat there (the
// trim surface's floor); a hole that cut makes inside the gum is closed by a flat cap facing up. The
// bottom is moved further down only to stay two clearances below every crown vertex;
// `BasePlane::height` then reports the height actually used. The plane is computed once from the rest
// arch so that every stage of a case shares it.
//
// Why the base cannot self-intersect: a scan's cut edge is ragged and often folds under itself seen along
// the occlusal axis, so walls extruded from it cross the gum. Instead the surface is first trimmed along
// a TRIM SURFACE that is a height field over the base plane, z = f(x, y): everything below it is cut
// away, and the walls go straight down from the cut. f is the upper envelope of downward paraboloids, one
// per rest border vertex b, f(x) = max(floor, max_b (h_b + trim_clearance - |x - x_b|² / (2 trim_radius))),
// so every border vertex lies below f and is cut away, and f falls off quickly inward (little gum is trimmed,
// the palate and everything farther than a few mm from the border are kept). Because f depends on the
// position over the plane only, a kept point directly above or below a point of the cut has a height of
// at least f there, i.e. at least the cut's height: nothing kept lies in the wall below the cut, and two
// points of the cut never project onto the same point of the plane (the cut seen from above is a set of
// disjoint simple polygons, so the bottom's constrained triangulation always exists). The one
// approximation: the cut is the zero set of s = height - f interpolated linearly along the mesh edges
// (f is smooth on the scale of an edge; checked with CGAL on the real scans in the tests). Crowns are
// never trimmed: where the cut would enter a crown (an intra-oral scan whose cut edge runs right under
// a margin) it follows the crown's margin instead, and the wall starts at the margin; a kept point above
// such a margin point is still above it, so the argument holds but for crown surface lying under its
// own margin.
#pragma once

#include <limits>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct BaseOptions {
  double height = 16.0;  ///< mm, bottom plane to the lowest margin point (13-19 mm clinically)
  /// mm: the trim surface's floor lies this far above the bottom (gum deeper down, a palate vault, is cut
  /// flat there), and the bottom is lowered below the asked height only to stay two clearances below
  /// every crown vertex.
  double clearance = 1.0;
  /// mm, curvature radius of the trim surface's paraboloids (larger: smoother cut, more trimmed)
  double trim_radius = 1.5;
  double trim_clearance = 0.1;  ///< mm, how far above each border vertex the trim surface passes
};

struct BasePlane {
  Vec3 up = Vec3::UnitZ();  ///< unit occlusal direction; the bottom is {x : up . x = offset}
  double offset = 0.0;      ///< mm
  double height = 0.0;      ///< mm, bottom to the lowest margin point, as used
  /// The trim surface: one paraboloid apex per rest border vertex, as (e1 . p, e2 . p, up . p +
  /// trim_clearance) with e1 = up.unitOrthogonal(), e2 = up x e1 (mm). Empty: the border of the surface
  /// given to add_flat_base is used.
  std::vector<Vec3> trim_apices;
  double trim_radius = 3.0;     ///< mm
  double trim_clearance = 0.1;  ///< mm, used when trim_apices is empty
  /// mm along up: the trim surface never lies lower (bottom + clearance), so gum deeper than that (a
  /// palate vault) is cut flat there and closed by a flat cap.
  double trim_floor = -std::numeric_limits<double>::infinity();
  double min_crown_clearance = 0.0;  ///< mm, lowest crown vertex above the trim surface (rest arch; < 0:
                                     ///< the cut follows that crown's margin there)
  /// Per arch vertex, non-zero: never trimmed (the crown vertices of the arch given to base_plane). Empty:
  /// every vertex may be trimmed. The stage models of the arch share its vertex order.
  std::vector<char> protected_vertices;
};

/// Throws InvalidInput for a height, clearance or trim radius <= 0 or a zero direction; TopologyError
/// when the arch has no border (a closed scan needs no base).
BasePlane base_plane(const Mesh& arch, const ArchParts& parts, const Vec3& occlusal,
                     const BaseOptions& options = {});

/// The trim surface's height (along plane.up) over the point p; -infinity far from every apex.
double trim_height(const BasePlane& plane, const Vec3& p);

struct FlatBase {
  Mesh mesh;                   ///< the trimmed surface, its walls and the bottom
  int surface_vertices = 0;    ///< the first surface_vertices vertices are the trimmed surface's
  int surface_faces = 0;       ///< the first surface_faces faces are the trimmed surface's; the walls follow
  int trimmed_faces = 0;       ///< faces of the surface cut away wholly or in part
  int dropped_faces = 0;       ///< kept faces of pieces the cut separated from the largest piece (dropped)
  bool smoothed_wall = false;  ///< the lower wall follows the smoothed outline (else the cut's own)
  int loops = 0;               ///< border loops of the trimmed surface (one wall each)
  double max_snap = 0.0;       ///< mm, largest move of a vertex onto the cut (to avoid sliver faces)
  double min_wall_height = 0.0;  ///< mm, lowest cut point above the bottom
};

/// The surface trimmed along the plane's trim surface, each border loop of the trimmed part extruded
/// straight down (along -up) to the bottom plane, and the bottom closed by a constrained Delaunay
/// triangulation of the loops seen along up (CGAL). The walls have three bands (cut -> 0.3 mm below it ->
/// 0.3 mm above the bottom -> bottom) so that the middle band's vertex normals are the wall's own.
/// The surface must be manifold and open. Throws TopologyError when the trimmed surface has no border
/// (nothing was cut: the surface is closed) or the loops seen along up cross (only possible for a surface
/// that intersects itself), InvalidInput when the bottom is not below the trimmed surface.
FlatBase add_flat_base(const Mesh& surface, const BasePlane& plane);

}  // namespace orthoset
