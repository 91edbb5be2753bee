// The frame of a scanned arch, found from the geometry alone (scans come in any orientation).
//
// occlusal: the direction from the gingiva to the biting surfaces. The axis is the direction of least
//   spread of the surface (an arch is wide and deep but flat); its sign is that of the surface's vector
//   area (sum of area-weighted face normals), which for an open scan of crowns standing on gingiva points
//   towards the crowns. A closed scan (no border, vector area ~0) falls back to the side where the more
//   convex (cusp) vertices lie.
// arch: a parabola fitted in the occlusal plane through the highest part of the surface (the crowns);
//   `anterior` points from the molars to the apex (the incisors), `lateral` completes the frame
//   (lateral = anterior x occlusal, so it is a fixed side of the image, not yet the patient's right).
#pragma once

#include <span>
#include <vector>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

struct ArchFrame {
  Vec3 origin = Vec3::Zero();     ///< mm: apex of the fitted arch parabola, in the occlusal plane
  Vec3 occlusal = Vec3::UnitZ();  ///< unit
  Vec3 anterior = Vec3::UnitY();  ///< unit, perpendicular to occlusal
  Vec3 lateral = Vec3::UnitX();   ///< unit, anterior x occlusal
  double curvature = 0.0;         ///< 1/mm: the parabola y = -curvature * x² (arch frame coordinates)
  /// Position in the arch frame: x lateral, y anterior, z occlusal height (mm).
  Vec3 local(const Vec3& p) const {
    return {(p - origin).dot(lateral), (p - origin).dot(anterior), (p - origin).dot(occlusal)};
  }
  /// Signed arc length (mm) along the parabola to the foot of the perpendicular from the point's projection
  /// onto the occlusal plane; negative on the -lateral side.
  double arch_position(const Vec3& p) const;
};

/// Throws InvalidInput for a mesh with fewer than 10 vertices.
ArchFrame find_arch_frame(const Mesh& mesh, const MeshTopology& topo, const Curvature& curvature);

}  // namespace orthoset
