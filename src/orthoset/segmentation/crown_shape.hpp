// The shape of a crown around a user's seed (seeded mode): the tooth type's textbook size and the line
// through the neighbouring teeth's seeds give each seed a metric (Seed::metric) under which its flood's
// free area and size limit are ellipsoids, longer bucco-lingually than along the arch.
//
// A seed a user clicks at a crown's centre lies on a cusp more often than at the crown's middle: on an
// upper premolar it sits on one cusp and the other cusp lies 6-8 mm away across the central fissure,
// beyond a round free disk and size limit sized by the mesio-distal width (docs/segmentation.md, "Seeded
// mode, round 14 (seg14d)"). Lengths across the arch (in the occlusal plane) count width / depth times
// as much as lengths along it; occlusal heights count in full. Each seed also gets a cell among its
// seeded neighbours along the arch (crown_cells, Seed::cell_scale): its flood does not reach far past the
// contact with the next crown (docs/segmentation.md, "Seeded mode, round 15 (seg15c)").
#pragma once

#include <span>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/region_growing.hpp"

namespace orthoset {

/// mm: the mesio-distal crown width of a permanent tooth's type (FDI 11-48; the flood's size limits,
/// ToothSegmenter's crown radius): textbook_crown_width of crown_widths.hpp, the module's one table of
/// widths; 0 for any other number.
double typical_crown_width(int fdi);
/// mm: a numbered tooth's free radius, `free_radius` capped at half its typical_crown_width plus `margin`
/// (so that a small tooth's free disk does not reach over its neighbour); -1 for a tooth of no known type
/// or a negative margin (the caller's own value then holds).
double crown_free_radius(int fdi, double free_radius, double margin);
/// mm: the bucco-lingual crown depth of a permanent tooth's type (FDI 11-48, textbook means); 0 for any
/// other number.
double typical_crown_depth(int fdi);

/// The direction in which the mesh's vertices spread least: an arch's occlusal axis, up to its sign.
Vec3 least_spread_axis(const Mesh& mesh);

struct PlacedSeed {
  Vec3 position;  ///< mm
  int fdi = 0;    ///< FDI number (0 = not numbered: no shape)
};

/// One metric per seed (Seed::metric): M = a a' + s² b b' + n n', with n = `occlusal` (unit), a the
/// direction along the arch at the seed (the line from the previous to the next tooth of its arch that
/// has a seed, in the occlusal plane), b = n x a across it, and s = min(1, width / depth) of its type.
/// Zero (plain lengths) for a seed with no number, s = 1, or a tooth that has a seeded neighbour on one
/// side only (the end of an arch). Several seeds of one number: the first one places the tooth.
std::vector<Eigen::Matrix3d> crown_metrics(std::span<const PlacedSeed> seeds, const Vec3& occlusal);

/// A seed's cell among its neighbours along the arch (Seed::cell_scale, Seed::rivals).
struct CrownCell {
  double scale = 0;  ///< mm: half the typical mesio-distal width of its type (0: no number, no cell)
  std::array<CellRival, 2> rivals{};
};

/// One cell per seed: a numbered seed's rivals are the previous and the next tooth of its arch that has a
/// seed (the first seed of that number), each with its own scale. The crown of a tooth seeded at its
/// centre ends at the contact with its neighbour, which lies where the lengths from the two seeds are
/// about in the ratio of the two crowns' widths.
std::vector<CrownCell> crown_cells(std::span<const PlacedSeed> seeds);

/// Whether a tooth type's seed gets a crown centre (crown_centres): the upper premolars and molars
/// (FDI 14-18, 24-28) and the lower premolars (34, 35, 44, 45). Not the lower molars (seeded mean tooth
/// IoU over the 68 lower scans: none 0.9355, premolars 0.9372, premolars and molars 0.9371, molars alone
/// 0.9342; docs/segmentation.md, "Seeded outlines, round 18 (seg18e)").
bool centres_crown(int fdi);

struct CrownCentreOptions {
  /// 1/mm: beyond its free radius the crown's core does not cross a vertex this concave. Seeded mode, 157
  /// scans: 0.5 / 0.8 / 1.2 / walls only gave mean tooth IoU 0.9359 / 0.9357 / 0.9356 / 0.9355 and 13 /
  /// 12 / 12 / 13 missed, 0.3 0.9351 and 15 (docs/segmentation.md, "Seeded misses, round 17 (seg17c)").
  double barrier = 0.8;
  /// mm: a centre nearer than this to the seed (straight) is none: the seed is central enough, and a
  /// second origin a fraction of a mm off only widens the free area (the synthetic open upper arch at 20k
  /// vertices, seed 1: 17 floods 215 gum vertices from a centre 0.48 mm off; seeded 0.9640 -> 0.9448).
  /// 157 scans, seeded: 0 / 1 / 1.5 mm gave mean tooth IoU 0.9362 / 0.9361 / 0.9354.
  double min_shift = 1.0;
};

/// Seeded mode's crown centres (Seed::centre_vertex), one per seed (-1: none). A user's seed on an upper
/// premolar or molar (centres_crown; `placed[i]`, for the first placed.size() seeds) may lie on one cusp, and
/// the other cusp 6-9 mm across the arch (the most central vertex of the labelled crown of
/// t3ds-4O6ZE6F3-upper 25, iosseg-068-upper 25, iosseg-088-upper 24; docs/segmentation.md, "Seeded misses,
/// round 17 (seg17c)"). Its flood, its cell and its ties, all measured from the seed, then give the far half
/// to the gum or a neighbour. The seed's core is what it reaches within its size limit (Seed::radius in
/// Seed::metric, straight) along paths that cross no painted wall and, beyond its free radius
/// (Seed::free_radius, along the path), no vertex of `options.barrier` or more. The core's centroid, moved to
/// the seed's line across the arch (in the occlusal plane, normal to the line through the previous and next
/// seeded tooth of its arch, or to the line to the one it has; none: no centre), gives the centre: the core's
/// vertex nearest to it across `occlusal` (unit). None within `options.min_shift` of the seed. `growing`
/// gives the radii a seed leaves at 0.
std::vector<int> crown_centres(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                               std::span<const Seed> seeds, std::span<const PlacedSeed> placed,
                               const Vec3& occlusal, const GrowingOptions& growing,
                               const CrownCentreOptions& options = {});

/// crown_centres' state between calls on one mesh and topology (its incremental form): each seed's centre
/// with what it was found from. A seed's centre depends only on its vertex, its direction across the arch,
/// its metric, size limit and free radius (straight from `seeds` and `growing`), the options, the occlusal
/// axis, and the barrier at the vertices within its size limit (in its metric) of its vertex: the core
/// reaches no farther.
struct CrownCentreState {
  struct Entry {
    int vertex = -1;
    Vec3 across = Vec3::Zero();
    Eigen::Matrix3d metric = Eigen::Matrix3d::Zero();
    double radius = 0, free_radius = 0;
    int centre = -1;
  };
  std::vector<Entry> entries;  ///< the last call's seeds that have a direction across the arch
  /// The vertices whose barrier changed since the last call (the caller lists them): a seed's entry with
  /// one of them within its size limit is found again.
  std::vector<int> barrier_changed;
  bool all_changed = true;  ///< the barrier changed everywhere (or no call yet): every centre is found again
  CrownCentreOptions options = {};  ///< the last call's options, painted wall and occlusal axis
  double painted_wall = 0;
  Vec3 occlusal = Vec3::Zero();
};

/// crown_centres with `state`: a seed whose inputs (see CrownCentreState) equal those of an entry of the
/// last call takes its centre from there, the others are found as crown_centres finds them; the result is
/// crown_centres' exactly. Then `state` holds this call's seeds, and barrier_changed is empty.
std::vector<int> crown_centres(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                               std::span<const Seed> seeds, std::span<const PlacedSeed> placed,
                               const Vec3& occlusal, const GrowingOptions& growing,
                               const CrownCentreOptions& options, CrownCentreState& state);

}  // namespace orthoset
