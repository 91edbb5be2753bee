// Triangle mesh of the zero level set of an implicit field, through an OpenVDB narrow-band level set.
//
// The field is sampled on a sparse voxel grid: blocks of 8^3 voxels whose centre value shows the surface
// cannot be near (|f| > lipschitz * (block half-diagonal + band)) are skipped, the others are filled in
// parallel, the sign is flood-filled, and openvdb::tools::volumeToMesh extracts the surface (quads split
// along their shorter diagonal). The result is closed, outward-oriented (counter-clockwise seen from
// where f > 0) and depends only on the field and the options, not on the thread count.
// Preconditions: f is negative inside, positive outside, |grad f| <= lipschitz, and the surface lies
// inside `bounds`. Throws InvalidInput for a non-positive voxel size or an empty box.
#pragma once

#include <functional>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/progress.hpp"

namespace orthoset {

using ScalarField = std::function<double(const Vec3&)>;

struct ImplicitMeshOptions {
  double voxel_size = 0.25;  ///< mm
  BoundingBox bounds;        ///< region to sample (mm)
  double lipschitz = 2.0;    ///< upper bound of |grad f| used to skip empty blocks
  int band_voxels = 3;       ///< narrow-band half-width (voxels)
  ProgressCallback progress = {};
};

Mesh mesh_implicit(const ScalarField& field, const ImplicitMeshOptions& options);

}  // namespace orthoset
