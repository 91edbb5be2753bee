// orthoset convert IN OUT: any supported mesh format to any other (format of OUT from its extension).
#include <fmt/core.h>

#include <memory>

#include "commands.hpp"
#include "json_output.hpp"
#include "orthoset/io/mesh_io.hpp"

namespace orthoset::cli {
namespace {

struct ConvertArgs {
  std::string in, out, format;
  double weld = 0.0;
  bool json = false;
};

void run_convert(const ConvertArgs& a) {
  const Mesh mesh = read_mesh(a.in, {.weld_tolerance = a.weld});
  WriteOptions w;
  if (a.format == "stl") w.format = MeshFormat::kStlBinary;
  if (a.format == "ply") w.format = MeshFormat::kPly;
  if (a.format == "obj") w.format = MeshFormat::kObj;
  write_mesh(mesh, a.out, w);
  if (a.json) {
    print_json(
        {{"input", a.in}, {"output", a.out}, {"vertices", mesh.num_vertices()}, {"faces", mesh.num_faces()}});
  } else {
    fmt::print("wrote {} ({} vertices, {} faces)\n", a.out, mesh.num_vertices(), mesh.num_faces());
  }
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  auto* cmd = app.add_subcommand("convert", "Convert a mesh between STL, PLY and OBJ (written atomically)");
  cmd->add_option("IN", args->in, "Input mesh (STL, PLY or OBJ; detected from content)")->required();
  cmd->add_option("OUT", args->out, "Output mesh; .stl = binary STL, .ply = binary PLY, .obj = OBJ")
      ->required();
  cmd->add_option("--format", args->format, "Output format, overriding the extension")
      ->check(CLI::IsMember({"stl", "ply", "obj"}));
  cmd->add_option("--weld", args->weld, "Weld tolerance (mm) for STL corners")->default_val(0.0);
  cmd->add_flag("--json", args->json, "Print a JSON summary");
  cmd->callback([args] { run_convert(*args); });
}

}  // namespace orthoset::cli
