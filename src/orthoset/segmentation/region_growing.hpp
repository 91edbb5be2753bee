// Region growing from seeds: every tooth grows from its seed vertex, the gingiva from its own seeds (the
// scan's open border), and they meet on the thinned boundary and the grooves.
//
// Marker-controlled watershed on the vertex graph: each vertex takes the label of the seed that reaches it
// along the path whose highest "barrier" value is lowest (barrier = concavity, 1/mm, quantised to
// `level_step`; thinned-boundary vertices carry `wall`), ties broken by the shorter path (mm). So a tooth
// floods its crown, stops at its groove, and only where the groove is broken do the fronts meet halfway.
// Beyond a wall the gingiva wins over a tooth that had to cross one too (GrowingOptions, wall rule).
// A seed may carry a crown shape (Seed::metric) and a cell among its neighbours (Seed::cell_scale): seeded
// mode's user seeds, whose teeth are numbered.
// Boundary vertices of the thinned feature get the label of whichever region claims them first.
// Cost O(V log V).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

/// A neighbouring tooth's seed, as a rival of a tooth's cell (Seed::rivals).
struct CellRival {
  Vec3 position = Vec3::Zero();  ///< mm: the neighbour's seed
  double scale = 0;              ///< mm: the neighbour's cell scale (0 = no rival)
};

struct Seed {
  int vertex = -1;          ///< seed vertex
  int label = 0;            ///< region id: 0 = gingiva, teeth > 0
  double radius = 0;        ///< mm: this tooth's GrowingOptions::tooth_radius (0 = the options' value)
  double free_radius = -1;  ///< mm: this tooth's GrowingOptions::tooth_free_radius (< 0 = the options' value)
  /// A crown-shaped free area and size limit (teeth only): a step or offset e counts sqrt(e' M e) mm
  /// towards this seed's free_radius and radius, M = `metric` (symmetric positive definite; an ellipsoid
  /// instead of a ball). Zero: plain lengths.
  Eigen::Matrix3d metric = Eigen::Matrix3d::Zero();
  /// Cell rule (teeth only): a tooth keeps to its cell among its neighbours along the arch, a
  /// multiplicatively weighted Voronoi cell. At a vertex p whose length from this seed, L, exceeds
  /// (1 + GrowingOptions::cell_margin) x cell_scale / r.scale x the length from a rival r's seed (both
  /// lengths in this seed's metric), the level rises by cell_slope per mm of the excess. cell_scale (mm):
  /// half the tooth's typical mesio-distal width; 0 = no cell.
  double cell_scale = 0;
  std::array<CellRival, 2> rivals{};  ///< the previous and the next seeded tooth of the arch (scale 0: none)
  /// A second origin of the same tooth (teeth only; -1: none): its front starts here too, with the same
  /// radii, metric and cell, its lengths (free radius, size limit, cell) measured from here. Seeded mode's
  /// crown centre (crown_centres, crown_shape.hpp) for a seed a user placed on one cusp.
  int centre_vertex = -1;
};

/// Whether two seeds grow alike from the same vertex: equal radius, free radius, metric, cell scale,
/// rivals and centre vertex (every field but `vertex` and `label`). A tooth whose seeds' growth changed must
/// be flooded again.
bool same_growth(const Seed& a, const Seed& b);

struct GrowingOptions {
  double level_step = 0.08;  ///< 1/mm: barrier values within one step count as equal (then distance decides)
  double wall = 1e3;         ///< barrier value of thinned-boundary vertices
  double concavity_weight = 0.0;  ///< path length counts (1 + w * barrier) per mm (w in mm)
  /// Teeth only (label > 0): barriers closer than this to the seed along the path are ignored (mm), so a
  /// seed in a fissure pit still floods its own crown.
  double tooth_free_radius = 2.5;
  /// Teeth only: beyond this path length (mm) the level rises by `size_slope` (1/mm per mm), so a tooth
  /// that leaks through a weak groove cannot flood the palate.
  double tooth_radius = 8.0;
  double size_slope = 0.1;
  bool euclidean_size = true;  ///< measure the tooth_radius straight from the seed (else along the path)
  /// Ridge rule, for the vertices of a groove (whose own barrier sets the level they are reached at): a
  /// front that steps onto one from a flat vertex (barrier < ridge_entry, 1/mm) wins a tie of levels there
  /// over a front that comes along or across the groove, the gingiva before a tooth, and only then does
  /// the shorter path decide (nearly always the tooth's, whose seed is nearer than the scan border). So a
  /// two-ring groove splits between its rings, and a one-ring groove's deepest line goes to the gum, as in
  /// the corpus' labels (docs/segmentation.md).
  bool gingiva_takes_ridges = true;
  bool teeth_take_ridges = true;
  double ridge_entry = 0.15;
  /// The barrier value of a painted wall (a groove the user drew: ToothSegmenter gives its vertices this
  /// value), which, unlike every other barrier, a tooth respects even within its free radius. Matched
  /// exactly: curvature barriers can be anything, up to +inf on degenerate vertices.
  double painted_wall = 1e9;
  /// Wall rule, for teeth: a tooth front that steps onto a wall vertex (barrier >= wall, not painted)
  /// farther along its path than its free radius and than wall_yield_radius (mm) goes on wall_yield_margin
  /// (1/mm, at least one level) above that wall's level, so a cell that the gingiva and a tooth can each
  /// reach only across a wall (a gingival collar closed off between the crowns' grooves and its edge on the
  /// palate, or a labial band under a sharp line, whose wall may be more concave than the crown's groove by
  /// 0.2-0.25 1/mm: docs/segmentation.md, "Synthetic sweep at the default resolution, round 15") goes to the
  /// gingiva unless the gingiva's wall is sharper than the tooth's by more than the margin. A cell
  /// inside a crown is still the tooth's: the gingiva cannot reach it but through the tooth. Walls within
  /// wall_yield_radius of the seed may be its own crown's fissures (a seed off the centre, free radius
  /// 2.5 mm): there the rule does not apply (docs/segmentation.md, "Barriers and the palatal collar").
  bool teeth_yield_at_walls = true;
  double wall_yield_radius = 3.0;
  double wall_yield_margin = 0.5;
  /// Cell rule (Seed::cell_scale): the slack beyond a tooth's cell before its level rises (a fraction of
  /// the weighted length to the rival: a seed is not always at its crown's middle, nor a crown of its
  /// type's width), and the rise (1/mm per mm of excess: ten times the size slope, so that a neighbour
  /// behind a groove of its own keeps its crown). Seeded mode, 157 scans: margin 0.35 / 0.5 gave mean
  /// tooth IoU 0.9330 / 0.9331, 0.2 / 0.7 lower (docs/segmentation.md, "Seeded mode, round 15 (seg15c)").
  double cell_margin = 0.5;
  double cell_slope = 1.0;
};

/// The flood's result per vertex: label (-1 = unreached), and the key it was reached with, so that a
/// later local change can restart the flood from the unchanged surroundings.
struct GrowthState {
  std::vector<int> labels;
  std::vector<double> level;  ///< flood level (units of level_step)
  std::vector<double> dist;   ///< path length from the seed (mm, concavity-weighted)
  std::vector<int> origin;    ///< seed vertex each vertex was reached from
};

/// Labels every vertex reachable from a seed (others get -1). `barrier`: one value >= 0 per vertex.
/// Throws InvalidInput on a seed vertex (or centre vertex) out of range.
GrowthState grow_regions(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                         std::span<const Seed> seeds, const GrowingOptions& options = {});

/// Incremental form: the vertices flagged in `free_mask` are cleared and flooded again, from the seeds
/// inside the mask and from every unchanged vertex next to it (with the key it was reached with); the
/// rest keeps its state. Returns the unchanged vertices next to the mask whose state no longer is the best
/// their neighbours offer (a full run would change them): with none, and every seed that changed inside
/// the mask, the result equals a full run (up to exact ties of keys); else the caller widens the mask
/// (ToothSegmenter adds their tooth or the gingiva near them) and runs again. Cost proportional to the
/// masked area (plus O(V) to list it).
std::vector<int> regrow_regions(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                                std::span<const Seed> seeds, const std::vector<char>& free_mask,
                                GrowthState& state, const GrowingOptions& options = {});
/// The same with the list of the flagged vertices given (`free_list`: every vertex flagged in free_mask,
/// each once): cost proportional to the masked area only.
std::vector<int> regrow_regions(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                                std::span<const Seed> seeds, const std::vector<char>& free_mask,
                                std::span<const int> free_list, GrowthState& state,
                                const GrowingOptions& options = {});

}  // namespace orthoset
