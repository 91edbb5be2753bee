// orthoset repair IN OUT: scan clean-up (see orthoset/repair/repair.hpp for the steps).
#include <fmt/core.h>

#include <memory>

#include "commands.hpp"
#include "json_output.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/repair/repair.hpp"
#include "progress_bar.hpp"

namespace orthoset::cli {
namespace {

struct RepairArgs {
  std::string in, out;
  RepairOptions options;
  bool keep_topology = false;
  bool json = false;
};

nlohmann::json to_json(const RepairReport& r) {
  return {{"before", cli::to_json(r.before)},
          {"after", cli::to_json(r.after)},
          {"units", cli::to_json(r.units)},
          {"rescaled", r.rescaled},
          {"vertices_merged", r.vertices_merged},
          {"degenerate_faces_removed", r.degenerate_faces_removed},
          {"duplicate_faces_removed", r.duplicate_faces_removed},
          {"debris_components_removed", r.debris_components_removed},
          {"debris_faces_removed", r.debris_faces_removed},
          {"debris_area_removed_mm2", r.debris_area_removed},
          {"faces_flipped", r.faces_flipped},
          {"vertices_duplicated", r.vertices_duplicated},
          {"holes_filled", r.holes_filled},
          {"holes_left_open", r.holes_left_open},
          {"hole_faces_added", r.hole_faces_added},
          {"unreferenced_vertices_removed", r.unreferenced_vertices_removed},
          {"warnings", r.warnings}};
}

void run_repair(RepairArgs& a) {
  Mesh mesh = read_mesh(a.in);
  const int v0 = mesh.num_vertices(), f0 = mesh.num_faces();
  a.options.fix_topology = !a.keep_topology;
  RepairReport r;
  {
    ProgressBar bar;
    a.options.progress = bar.callback();
    r = repair_mesh(mesh, a.options);
  }
  write_mesh(mesh, a.out);
  if (a.json) {
    nlohmann::json doc = to_json(r);
    doc["input"] = a.in;
    doc["output"] = a.out;
    doc["vertices"] = {{"before", v0}, {"after", mesh.num_vertices()}};
    doc["faces"] = {{"before", f0}, {"after", mesh.num_faces()}};
    print_json(doc);
    return;
  }
  fmt::print("read   {}: {} vertices, {} faces\n", a.in, v0, f0);
  fmt::print(
      "merged {} duplicate vertex(es); removed {} degenerate and {} duplicate face(s), {} unreferenced "
      "vertex(es)\n",
      r.vertices_merged, r.degenerate_faces_removed, r.duplicate_faces_removed,
      r.unreferenced_vertices_removed);
  fmt::print("debris {} component(s), {} face(s), {:.2f} mm² removed\n", r.debris_components_removed,
             r.debris_faces_removed, r.debris_area_removed);
  fmt::print(
      "topology: non-manifold edges {} -> {}, inconsistent edges {} -> {}; {} face(s) flipped, {} vertex(es) "
      "duplicated\n",
      r.before.non_manifold_edges, r.after.non_manifold_edges, r.before.inconsistent_edges,
      r.after.inconsistent_edges, r.faces_flipped, r.vertices_duplicated);
  fmt::print("holes  {} filled ({} faces added), {} left open\n", r.holes_filled, r.hole_faces_added,
             r.holes_left_open);
  for (const auto& w : r.warnings) fmt::print("warning: {}\n", w);
  fmt::print("wrote  {}: {} vertices, {} faces, {}\n", a.out, mesh.num_vertices(), mesh.num_faces(),
             r.after.is_watertight() ? "watertight" : (r.after.is_manifold() ? "manifold" : "not manifold"));
}

}  // namespace

void add_repair_command(CLI::App& app) {
  auto args = std::make_shared<RepairArgs>();
  auto* cmd = app.add_subcommand(
      "repair",
      "Clean up a scan: merge duplicate vertices, drop degenerate/duplicate faces and unreferenced vertices, "
      "remove debris, fix non-manifold edges and orientation, fill small holes, check units");
  cmd->add_option("IN", args->in, "Input mesh (STL, PLY or OBJ)")->required();
  cmd->add_option("OUT", args->out, "Output mesh (format from the extension; written atomically)")
      ->required();
  cmd->add_option("--merge-tolerance", args->options.merge_tolerance,
                  "Merge vertices closer than this (mm); 0 merges identical positions only")
      ->default_val(0.0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--min-area", args->options.min_component_area,
                  "Remove disconnected pieces smaller than this (mm²); the largest piece always stays")
      ->default_val(0.0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--min-faces", args->options.min_component_faces,
                  "Remove disconnected pieces with fewer faces than this")
      ->default_val(0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fill-holes", args->options.max_hole_perimeter,
                  "Fill holes whose boundary is at most this long (mm); 0 fills none")
      ->default_val(0.0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--report-only-topology", args->keep_topology,
                "Report non-manifold edges and inconsistent orientation but do not change them");
  cmd->add_flag(
      "--rescale", args->options.rescale_to_mm,
      "Rescale to millimetres when the size says metres, inches or micrometres (default: warn only)");
  cmd->add_flag("--json", args->json, "Print the repair report as JSON");
  cmd->callback([args] { run_repair(*args); });
}

}  // namespace orthoset::cli
