// orthoset info FILE [--labels L] [--json]: what a mesh file holds and what is wrong with it.
#include <fmt/core.h>

#include <map>
#include <memory>

#include "commands.hpp"
#include "json_output.hpp"
#include "orthoset/geometry/units.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset::cli {
namespace {

struct InfoArgs {
  std::string file, labels;
  double weld = 0.0;
  bool json = false;
};

const char* format_name(MeshFormat f) {
  switch (f) {
    case MeshFormat::kStlBinary:
      return "STL (binary)";
    case MeshFormat::kStlAscii:
      return "STL (ASCII)";
    case MeshFormat::kPly:
      return "PLY";
    case MeshFormat::kObj:
      return "OBJ";
    case MeshFormat::kUnknown:
      break;
  }
  return "unknown";
}

const char* jaw_name(Jaw j) {
  switch (j) {
    case Jaw::kUpper:
      return "upper";
    case Jaw::kLower:
      return "lower";
    case Jaw::kUnknown:
      break;
  }
  return "unknown";
}

void run_info(const InfoArgs& a) {
  const Mesh mesh = read_mesh(a.file, {.weld_tolerance = a.weld});
  const MeshFormat format = detect_format(a.file);
  const MeshTopology topo(mesh);
  const ManifoldReport r = manifold_report(mesh, topo);
  const BoundingBox box = bounding_box(mesh);
  const UnitGuess units = guess_units(box);
  const double area = surface_area(mesh);

  nlohmann::json doc = {{"file", a.file},
                        {"format", format_name(format)},
                        {"vertices", mesh.num_vertices()},
                        {"faces", mesh.num_faces()},
                        {"has_colors", mesh.has_colors()},
                        {"has_normals", mesh.has_normals()},
                        {"bounding_box_mm", to_json(box)},
                        {"units", to_json(units)},
                        {"surface_area_mm2", area},
                        {"mean_edge_length_mm", mean_edge_length(mesh)},
                        {"topology", to_json(r)},
                        {"holes", r.boundary_loops}};
  if (r.is_watertight()) doc["enclosed_volume_mm3"] = enclosed_volume(mesh);

  std::map<int, int> per_label;
  std::unique_ptr<ToothLabels> labels;
  if (!a.labels.empty()) {
    labels = std::make_unique<ToothLabels>(read_labels(a.labels));
    try {
      check_labels_match(*labels, mesh, a.labels, a.file);
    } catch (const InvalidInput& e) {
      throw CheckFailed(e.what());
    }
    for (int l : labels->labels) ++per_label[l];
    nlohmann::json teeth = nlohmann::json::array();
    for (const auto& [fdi, count] : per_label) {
      if (fdi != 0) teeth.push_back({{"fdi", fdi}, {"vertices", count}});
    }
    doc["labels"] = {{"file", a.labels},
                     {"jaw", jaw_name(labels->jaw)},
                     {"id_patient", labels->id_patient},
                     {"gingiva_vertices", per_label.count(0) ? per_label[0] : 0},
                     {"teeth", teeth},
                     {"tooth_count", teeth.size()}};
  }
  if (a.json) {
    print_json(doc);
    return;
  }
  fmt::print("file         {}\n", a.file);
  fmt::print("format       {}\n", format_name(format));
  fmt::print("vertices     {}{}{}\n", mesh.num_vertices(), mesh.has_colors() ? " (with colours)" : "",
             mesh.has_normals() ? " (with normals)" : "");
  fmt::print("faces        {}\n", mesh.num_faces());
  if (!box.empty()) {
    fmt::print("bounding box [{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}]\n", box.min.x(),
               box.min.y(), box.min.z(), box.max.x(), box.max.y(), box.max.z());
    fmt::print("extent       {:.3f} x {:.3f} x {:.3f}\n", box.extent().x(), box.extent().y(),
               box.extent().z());
  }
  fmt::print("units        {} ({})\n", unit_name(units.unit), units.message);
  fmt::print("area         {:.2f} mm²   mean edge {:.3f} mm\n", area, mean_edge_length(mesh));
  fmt::print("components   {}\n", r.components);
  fmt::print("holes        {} boundary loop(s), {} boundary edge(s)\n", r.boundary_loops, r.boundary_edges);
  fmt::print("manifold     {} ({} non-manifold edge(s), {} non-manifold vertex(es))\n",
             r.is_manifold() ? "yes" : "no", r.non_manifold_edges, r.non_manifold_vertices);
  fmt::print("oriented     {} ({} inconsistent edge(s))\n", r.is_oriented() ? "yes" : "no",
             r.inconsistent_edges);
  fmt::print("watertight   {}", r.is_watertight() ? "yes" : "no");
  if (r.is_watertight()) fmt::print(" (volume {:.2f} mm³)", enclosed_volume(mesh));
  fmt::print("\n");
  if (r.degenerate_faces || r.isolated_vertices) {
    fmt::print("defects      {} degenerate face(s), {} unreferenced vertex(es)\n", r.degenerate_faces,
               r.isolated_vertices);
  }
  if (labels) {
    fmt::print("labels       {} ({} jaw, patient \"{}\")\n", a.labels, jaw_name(labels->jaw),
               labels->id_patient);
    fmt::print("  gingiva    {} vertices\n", per_label.count(0) ? per_label[0] : 0);
    std::string teeth;
    int n = 0;
    for (const auto& [fdi, count] : per_label) {
      if (fdi == 0) continue;
      teeth += fmt::format("{}{}({})", n++ ? " " : "", fdi, count);
    }
    fmt::print("  teeth      {}: {}\n", n, teeth.empty() ? "none" : teeth);
  }
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  auto* cmd = app.add_subcommand(
      "info", "Print counts, bounding box, unit guess, components, holes, manifoldness and a label summary");
  cmd->add_option("FILE", args->file, "Mesh file (STL, PLY or OBJ; detected from content)")->required();
  cmd->add_option(
      "--labels,-l", args->labels,
      "Teeth3DS label JSON to check against the mesh (exit code 5 when it belongs to another mesh)");
  cmd->add_option("--weld", args->weld, "Weld tolerance (mm) for STL corners")->default_val(0.0);
  cmd->add_flag("--json", args->json, "Print one JSON document instead of text");
  cmd->callback([args] { run_info(*args); });
}

}  // namespace orthoset::cli
