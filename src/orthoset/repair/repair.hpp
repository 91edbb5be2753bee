// Scan clean-up in one call: the steps of weld.hpp, faces.hpp, orient.hpp and fill_holes.hpp in the
// order that makes each one's precondition hold, plus the units check of geometry/units.hpp.
//
//   1. units check (warns; rescales only when asked)   5. cut non-manifold edges/vertices apart and
//   2. merge duplicate vertices                           make the orientation consistent (optional)
//   3. drop degenerate and duplicate faces             6. fill holes up to a boundary length
//   4. remove small disconnected debris                7. drop unreferenced vertices
// Colours and normals stay with their vertices. Every number of what was found and done is reported.
#pragma once

#include <string>
#include <vector>

#include "orthoset/geometry/units.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/progress.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {

struct RepairOptions {
  double merge_tolerance = 0.0;     ///< mm: vertices closer than this are merged (0: identical positions)
  double min_component_area = 0.0;  ///< mm²: smaller disconnected pieces are removed (0: keep)
  int min_component_faces = 0;      ///< pieces with fewer faces are removed (0: keep)
  bool fix_topology = true;         ///< cut non-manifold edges apart and make the orientation consistent
  double max_hole_perimeter = 0.0;  ///< mm: holes with a boundary up to this length are filled (0: none)
  bool rescale_to_mm = false;       ///< apply the unit guess's factor when the size says m/in/µm
  ProgressCallback progress = {};
};

struct RepairReport {
  ManifoldReport before, after;
  UnitGuess units;        ///< guess on the input size
  bool rescaled = false;  ///< whether units.scale_to_mm was applied
  int vertices_merged = 0;
  int degenerate_faces_removed = 0;
  int duplicate_faces_removed = 0;
  int debris_components_removed = 0;
  int debris_faces_removed = 0;
  double debris_area_removed = 0.0;  ///< mm²
  int faces_flipped = 0;
  int vertices_duplicated = 0;  ///< to cut non-manifold edges/vertices
  int holes_filled = 0;
  int holes_left_open = 0;
  int hole_faces_added = 0;
  int unreferenced_vertices_removed = 0;
  /// Sentences for the user about what is still wrong or suspicious (units, remaining defects).
  std::vector<std::string> warnings;
};

/// Repairs `mesh` in place. Throws InvalidInput when the mesh fails validate() or an option is out of
/// range (negative tolerance, area or perimeter).
RepairReport repair_mesh(Mesh& mesh, const RepairOptions& options = {});

}  // namespace orthoset
