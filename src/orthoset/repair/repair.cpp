#include "orthoset/repair/repair.hpp"

#include <fmt/format.h>

#include <cmath>

#include "orthoset/mesh/error.hpp"
#include "orthoset/repair/faces.hpp"
#include "orthoset/repair/fill_holes.hpp"
#include "orthoset/repair/orient.hpp"
#include "orthoset/repair/weld.hpp"

namespace orthoset {

RepairReport repair_mesh(Mesh& mesh, const RepairOptions& options) {
  validate(mesh, "repair input");
  auto check = [](double x, const char* what) {
    if (!std::isfinite(x) || x < 0.0)
      throw InvalidInput(fmt::format("repair: {} must be >= 0, not {}", what, x));
  };
  check(options.merge_tolerance, "the merge tolerance (mm)");
  check(options.min_component_area, "the debris area (mm²)");
  check(options.max_hole_perimeter, "the hole perimeter (mm)");
  if (options.min_component_faces < 0) throw InvalidInput("repair: the debris face count must be >= 0");

  RepairReport r;
  const auto& cb = options.progress;
  report(cb, 0.0, "repair: checking");
  r.before = manifold_report(mesh);
  r.units = guess_units(mesh);
  if (!r.units.is_millimetres()) {
    if (options.rescale_to_mm && r.units.unit != LengthUnit::kUnknown) {
      scale_mesh(mesh, r.units.scale_to_mm);
      r.rescaled = true;
      r.warnings.push_back(fmt::format("{} Rescaled by {}.", r.units.message, r.units.scale_to_mm));
    } else {
      r.warnings.push_back(r.units.message);
    }
  }
  report(cb, 0.1, "repair: merging vertices");
  r.vertices_merged = merge_duplicate_vertices(mesh, options.merge_tolerance);
  report(cb, 0.2, "repair: faces");
  const FaceCleanup fc = remove_degenerate_and_duplicate_faces(mesh);
  r.degenerate_faces_removed = fc.degenerate_removed;
  r.duplicate_faces_removed = fc.duplicate_removed;
  report(cb, 0.3, "repair: debris");
  const DebrisRemoval dr = remove_small_components(
      mesh, {.min_area = options.min_component_area, .min_faces = options.min_component_faces});
  r.debris_components_removed = dr.components_removed;
  r.debris_faces_removed = dr.faces_removed;
  r.debris_area_removed = dr.area_removed;
  r.unreferenced_vertices_removed = remove_unreferenced_vertices(mesh);
  if (options.fix_topology) {
    report(cb, 0.45, "repair: orientation");
    const OrientResult orient = orient_and_cut_non_manifold(mesh);
    r.faces_flipped = orient.faces_flipped;
    r.vertices_duplicated = orient.vertices_duplicated;
  }
  report(cb, 0.7, "repair: holes");
  const HoleFilling holes = fill_small_holes(mesh, options.max_hole_perimeter);
  r.holes_filled = holes.filled;
  r.holes_left_open = holes.left_open + holes.failed;
  r.hole_faces_added = holes.faces_added;
  if (holes.failed > 0) {
    r.warnings.push_back(
        fmt::format("{} small hole(s) could not be triangulated and stay open.", holes.failed));
  }
  r.unreferenced_vertices_removed += remove_unreferenced_vertices(mesh);
  report(cb, 0.9, "repair: checking");
  r.after = manifold_report(mesh);
  if (!r.after.is_manifold()) {
    r.warnings.push_back(
        fmt::format("The result still has {} non-manifold edge(s) and {} non-manifold vertex(es).",
                    r.after.non_manifold_edges, r.after.non_manifold_vertices));
  }
  if (!r.after.is_oriented()) {
    r.warnings.push_back(
        fmt::format("The result still has {} inconsistently oriented edge(s).", r.after.inconsistent_edges));
  }
  if (mesh.faces.empty()) r.warnings.push_back("Nothing is left of the mesh after repair.");
  report(cb, 1.0, "repair");
  return r;
}

}  // namespace orthoset
