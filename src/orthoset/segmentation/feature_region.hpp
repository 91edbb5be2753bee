// The concave feature region of a scanned arch: where the gingival grooves and the interproximal gaps are.
//
// A vertex is a feature vertex when its smaller principal curvature k_min is below -threshold (1/mm),
// i.e. the surface is strongly concave across some direction (see geometry/curvature.hpp). Specks —
// connected feature components with less than `min_speck_area` of surface — are removed, and holes in the
// band smaller than `min_hole_area` are filled. Thinning keeps a closed wall around every hole, so a hole
// is a tooth's crown only when it is at least a crown's size; the smaller ones are cusps ringed by fissures
// (their wall cut the crown they lie on) and specks of the palate (docs/segmentation.md, "Whole crowns,
// round 12").
//
// Collar gaps: a band broken by one vertex is not a wall (thinning erodes a broken loop back to its
// junctions), so a tooth floods through the break into whatever the band should have closed off. A
// one-vertex gap (a vertex outside the band with two or more runs of band vertices around it) is filled
// when filling it closes off, on one side, a piece of surface shaped like a gingival collar: longer from the
// gap than any crown (`collar_min_extent`, along the surface), narrow (`collar_max_width`: its area over
// that extent), of `min_hole_area` to `collar_max_area`. A piece of a crown that a fissure cuts off is
// never that long and thin; on the 157 real scans 6 gaps qualify, each closing off gingiva
// (docs/segmentation.md, "Barriers and the palatal collar, round 14").
#pragma once

#include <span>
#include <vector>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

struct FeatureOptions {
  double threshold = 0.25;        ///< 1/mm: feature where k_min < -threshold
  double curvature_radius = 1.0;  ///< mm: neighbourhood of the curvature fit (CurvatureOptions::radius)
  double min_speck_area = 1.5;    ///< mm²: smaller feature components are removed
  /// mm²: smaller holes in the band (components outside it) are filled. On the 157 real scans the holes
  /// of 1.5-10 mm² lie 249 on the gingiva, 62 inside one crown and 3 across an outline; the smallest crown
  /// labelled is 6.6 mm² (a tooth breaking through), most are 30-100 mm².
  double min_hole_area = 10.0;
  double collar_min_extent = 14.0;  ///< mm: a collar gap's closed-off side reaches this far from it (0 = off)
  double collar_max_width = 2.5;    ///< mm: ... and its area over that extent is at most this
  double collar_max_area = 100.0;   ///< mm²: ... and its area at most this
};

/// One flag per vertex (1 = feature). Cost O(V).
std::vector<char> concave_feature_region(const Mesh& mesh, const MeshTopology& topo,
                                         const Curvature& curvature, const FeatureOptions& options = {});

/// Fills the collar gaps of `flags` (see above; judged on the region as given, all filled together).
/// Returns the number filled. Cost O(gaps x the area searched, at most collar_max_area around each).
int fill_collar_gaps(const Mesh& mesh, const MeshTopology& topo, std::vector<char>& flags,
                     std::span<const double> vertex_area, const FeatureOptions& options);

/// Removes connected components of `value` in `flags` (vertex graph) whose area (the sum of their
/// `vertex_area`s, mm²: vertex_areas) is below min_area, setting them to !value. Returns the number removed.
int remove_small_components(std::span<const double> vertex_area, const MeshTopology& topo,
                            std::vector<char>& flags, char value, double min_area);

/// Vertex areas (one third of the incident face areas, mm²).
std::vector<double> vertex_areas(const Mesh& mesh);

}  // namespace orthoset
