// Automatic seeds: one per tooth, with no click.
//
// 1. The arch frame (arch_frame.hpp): occlusal direction and arch parabola.
// 2. Crown candidates: connected pieces of the surface left when the concave feature region (k_min below
//    -candidate_threshold) is cut out; pieces with at least min_tooth_area of surface whose top lies within
//    max_depth of the highest crown level, that are not the gingiva (the largest piece, or one touching the
//    scan's border over more than a short stretch).
// 3. Along the arch: a piece much wider (arch length) than a tooth is split into as many teeth as fit;
//    pieces too small and too close to a neighbour (a cusp cut off by a fissure) join that neighbour.
// 4. Each tooth's seed is its piece's most central vertex.
#pragma once

#include <vector>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/arch_frame.hpp"

namespace orthoset {

struct AutoSeedOptions {
  double candidate_threshold = 0.3;    ///< 1/mm: feature cut for crown candidates
  double min_tooth_area = 8.0;         ///< mm²: smaller pieces are cusps or specks
  double max_depth = 10.0;             ///< mm: a crown's top lies at most this far below the highest crowns
  double max_tooth_width = 12.5;       ///< mm arch length: wider pieces are split; molar merge cap
  double premolar_max_width = 8.5;     ///< mm: merge cap 20-34 mm from the midline
  double anterior_max_width = 7;       ///< mm: merge cap within 20 mm of the midline
  double max_arch_offset = 25.0;       ///< mm: pieces farther from the arch curve are gingiva
  double flat_arch_offset = 14.0;      ///< mm: pieces farther than this need crown-like convexity...
  double min_crown_kmax = 0.33;        ///< 1/mm: ...a mean k_max of at least this
  double anterior_extent = 20.0;       ///< mm from the midline: the incisors and canines
  double anterior_split_width = 10.0;  ///< mm: wider anterior pieces hold two teeth or more
  double gum_cut_depth = 4.0;  ///< mm: parts of the gingiva piece this close to the crown level are crowns
};

struct ToothCandidate {
  std::vector<int> vertices;
  Vec3 centroid = Vec3::Zero();       ///< mm
  double area = 0;                    ///< mm²
  double arch_position = 0;           ///< mm, signed arc length of the centroid
  double arch_min = 0, arch_max = 0;  ///< mm, extent along the arch
  int seed = -1;                      ///< most central vertex
};

struct AutoSeeds {
  ArchFrame frame;
  std::vector<ToothCandidate> teeth;  ///< ordered along the arch (ascending arch_position)
};

AutoSeeds find_tooth_seeds(const Mesh& mesh, const MeshTopology& topo, const Curvature& curvature,
                           const AutoSeedOptions& options = {});

}  // namespace orthoset
