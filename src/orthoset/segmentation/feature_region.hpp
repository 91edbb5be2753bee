// The concave feature region of a scanned arch: where the gingival grooves and the interproximal gaps are.
//
// A vertex is a feature vertex when its smaller principal curvature k_min is below -threshold (1/mm),
// i.e. the surface is strongly concave across some direction (see geometry/curvature.hpp). Specks —
// connected feature components with less than `min_speck_area` of surface — are removed, and so are
// holes of the same size inside the band (they would make the thinning keep useless little loops).
#pragma once

#include <vector>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

struct FeatureOptions {
  double threshold = 0.25;        ///< 1/mm: feature where k_min < -threshold
  double curvature_radius = 1.0;  ///< mm: neighbourhood of the curvature fit (CurvatureOptions::radius)
  double min_speck_area = 1.5;    ///< mm²: smaller feature components and holes in the band are removed
};

/// One flag per vertex (1 = feature). Cost O(V).
std::vector<char> concave_feature_region(const Mesh& mesh, const MeshTopology& topo,
                                         const Curvature& curvature, const FeatureOptions& options = {});

/// Removes connected components of `value` in `flags` (vertex graph) whose area (one third of the incident
/// face areas per vertex, mm²) is below min_area, setting them to !value. Returns the number removed.
int remove_small_components(const Mesh& mesh, const MeshTopology& topo, std::vector<char>& flags, char value,
                            double min_area);

/// Vertex areas (one third of the incident face areas, mm²).
std::vector<double> vertex_areas(const Mesh& mesh);

}  // namespace orthoset
