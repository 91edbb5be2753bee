// Per-vertex principal curvatures and directions, robust to scan noise.
//
// Sign convention: curvature is positive where the surface bends away from its outward normal (convex,
// e.g. a sphere seen from outside has k1 = k2 = 1/r > 0) and negative in concave places (the gingival
// groove between crown and gum has a strongly negative k_min). Units: 1/mm.
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/progress.hpp"

namespace orthoset {

struct CurvatureOptions {
  /// Neighbourhood radius (mm) over which the surface is fitted; larger is smoother and more robust to
  /// noise, smaller resolves finer grooves. 0 uses the one-ring only.
  double radius = 1.0;
  ProgressCallback progress = {};
};

struct Curvature {
  std::vector<double> k_max;             ///< larger principal curvature per vertex (1/mm)
  std::vector<double> k_min;             ///< smaller principal curvature per vertex (1/mm)
  std::vector<Vec3> dir_max;             ///< unit principal direction of k_max, tangent to the surface
  std::vector<Vec3> dir_min;             ///< unit principal direction of k_min
  std::vector<double> mean() const;      ///< (k_max + k_min) / 2
  std::vector<double> gaussian() const;  ///< k_max · k_min
};

Curvature principal_curvature(const Mesh& mesh, const CurvatureOptions& options = {});

}  // namespace orthoset
