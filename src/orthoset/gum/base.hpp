// A flat base for printing or milling an open (intra-oral) arch: the scan border is extruded straight
// down the occlusal axis to a plane and the plane is closed (clinical-conventions.md: "Printed or milled
// models: solid, flat base, 13-19 mm high").
//
// Height: `height` is measured along the occlusal axis from the bottom plane up to the lowest point of
// the gingival margins (the crowns stand on 13-19 mm of gum and base). The bottom is moved further down
// when needed so that it lies at least `clearance` below every scan vertex (upper arches with a palate
// vault reach deeper than their margins); `BasePlane::height` then reports the height actually used.
// The plane is computed once from the rest arch so that every stage of a case shares it.
#pragma once

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

struct BaseOptions {
  double height = 16.0;    ///< mm, bottom plane to the lowest margin point (13-19 mm clinically)
  double clearance = 1.0;  ///< mm, minimum distance of the bottom below every scan vertex
};

struct BasePlane {
  Vec3 up = Vec3::UnitZ();  ///< unit occlusal direction; the bottom is {x : up . x = offset}
  double offset = 0.0;      ///< mm
  double height = 0.0;      ///< mm, bottom to the lowest margin point, as used
};

/// Throws InvalidInput for a height or clearance <= 0 or a zero direction.
BasePlane base_plane(const Mesh& arch, const ArchParts& parts, const Vec3& occlusal,
                     const BaseOptions& options = {});

struct BorderPreparation {
  int smoothing_rounds = 0;     ///< outline smoothing steps needed (0 = the border was already simple)
  int moved_vertices = 0;       ///< gum vertices moved (border + `rings` rings)
  double max_displacement = 0;  ///< mm
};

/// Makes the region of an open scan's border a graph over the base plane before a base is added: where
/// the border seen along `up` folds under itself (an undercut at the cut edge), the border vertices are
/// moved sideways (perpendicular to `up`, heights kept) onto the smoothed, simple outline, and the gum
/// vertices up to `rings` rings inward are relaxed sideways after them (Jacobi umbrella steps of their
/// sideways components). Crowns are not touched; connectivity unchanged. Throws TopologyError as
/// add_flat_base. Run on the rest arch, before the morph's precompute.
BorderPreparation prepare_border_for_base(Mesh& arch, const ArchParts& parts, const Vec3& up, int rings = 6);

/// The surface with its single border loop extruded to the plane and the bottom closed by a constrained
/// Delaunay triangulation (CGAL). Throws TopologyError when the surface does not have exactly one border
/// loop, or when the border seen along the occlusal axis crosses itself (an undercut border cannot be
/// extruded straight down).
Mesh add_flat_base(const Mesh& surface, const BasePlane& plane);

}  // namespace orthoset
