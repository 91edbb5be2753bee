// orthoset synth: a synthetic dental arch (or a pair in occlusion) with ground-truth labels and poses.
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/synth/arch_synth.hpp"

namespace orthoset::cli {
namespace {

struct SynthArgs {
  std::string jaw = "upper";
  std::string form = "beta";
  std::string output;
  std::string labels, poses;
  std::vector<int> missing, ectopic;
  std::vector<std::string> rotate, tip, torque;
  int teeth = 14;
  bool open = false;
  bool json = false;
  SynthOptions options;
};

// "FDI:VALUE" items, e.g. "11:15".
void parse_adjustments(const std::vector<std::string>& items, const char* flag,
                       std::map<int, ToothAdjustment>& out, double ToothAdjustment::*field) {
  for (const std::string& item : items) {
    const auto colon = item.find(':');
    int fdi = 0;
    double value = 0;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      size_t used = 0;
      fdi = std::stoi(item.substr(0, colon), &used);
      value = std::stod(item.substr(colon + 1));
    } catch (const std::exception&) {
      throw InvalidInput(fmt::format("{} '{}': expected FDI:DEGREES, e.g. 11:15", flag, item));
    }
    out[fdi].*field += value;
  }
}

std::filesystem::path with_suffix(const std::filesystem::path& mesh, const std::string& jaw,
                                  const std::string& ext) {
  std::filesystem::path p = mesh;
  const std::string stem = p.stem().string();
  p.replace_filename(stem + (jaw.empty() ? "" : "-" + jaw) + ext);
  return p;
}

void run(SynthArgs& a) {
  SynthOptions& o = a.options;
  o.form = parse_arch_form(a.form);
  if (a.teeth != 12 && a.teeth != 14 && a.teeth != 16) {
    throw InvalidInput(fmt::format("--teeth {}: use 12, 14 or 16 teeth per arch", a.teeth));
  }
  o.teeth_per_quadrant = a.teeth / 2;
  o.closed = !a.open;
  o.malocclusion.missing = a.missing;
  o.malocclusion.ectopic = a.ectopic;
  parse_adjustments(a.rotate, "--rotate", o.malocclusion.adjust, &ToothAdjustment::rotation);
  parse_adjustments(a.tip, "--tip", o.malocclusion.adjust, &ToothAdjustment::tip);
  parse_adjustments(a.torque, "--torque", o.malocclusion.adjust, &ToothAdjustment::torque);
  const bool tty = isatty(fileno(stderr)) && !a.json;
  if (tty) {
    o.progress = [](double f, std::string_view stage) {
      const int w = 30, n = static_cast<int>(f * w + 0.5);
      fmt::print(stderr, "\r[{:<{}}] {:3.0f}% {:<10}", std::string(static_cast<size_t>(n), '#'), w, 100 * f,
                 stage);
      if (f >= 1.0) fmt::print(stderr, "\n");
    };
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path out(a.output);
  nlohmann::ordered_json summary;
  auto write_arch = [&](const SynthArch& arch, const std::filesystem::path& mesh_path,
                        const std::filesystem::path& labels_path) {
    write_mesh(arch.mesh, mesh_path);
    write_labels(arch.labels, labels_path);
    std::vector<int> teeth;
    for (const auto& t : arch.layout.teeth) teeth.push_back(t.fdi);
    summary["arches"].push_back({{"jaw", arch.labels.jaw == Jaw::kUpper ? "upper" : "lower"},
                                 {"mesh", mesh_path.string()},
                                 {"labels", labels_path.string()},
                                 {"vertices", arch.mesh.num_vertices()},
                                 {"faces", arch.mesh.num_faces()},
                                 {"voxel_size_mm", arch.voxel_size},
                                 {"teeth", teeth},
                                 {"missing", arch.layout.missing}});
  };
  std::filesystem::path poses_path =
      a.poses.empty() ? with_suffix(out, "", ".poses.json") : std::filesystem::path(a.poses);
  if (a.jaw == "both") {
    const SynthOcclusion occ = synthesize_occlusion(o);
    write_arch(occ.upper, with_suffix(out, "upper", out.extension().string()),
               with_suffix(out, "upper", ".json"));
    write_arch(occ.lower, with_suffix(out, "lower", out.extension().string()),
               with_suffix(out, "lower", ".json"));
    write_file_atomically(poses_path, tooth_poses_json({&occ.upper, &occ.lower}, o, &occ));
    summary["overjet_mm"] = occ.overjet;
    summary["overbite_mm"] = occ.overbite;
  } else if (a.jaw == "upper" || a.jaw == "lower") {
    const SynthArch arch = synthesize_arch(a.jaw == "upper" ? Jaw::kUpper : Jaw::kLower, o);
    write_arch(arch, out, a.labels.empty() ? with_suffix(out, "", ".json") : std::filesystem::path(a.labels));
    write_file_atomically(poses_path, tooth_poses_json({&arch}, o));
  } else {
    throw InvalidInput(fmt::format("--jaw '{}': use upper, lower or both", a.jaw));
  }
  summary["poses"] = poses_path.string();
  summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.json) {
    fmt::print("{}\n", summary.dump(2));
  } else {
    for (const auto& arch : summary["arches"]) {
      fmt::print("{} arch: {} vertices, {} teeth -> {} (labels {})\n", arch["jaw"].get<std::string>(),
                 arch["vertices"].get<int>(), arch["teeth"].size(), arch["mesh"].get<std::string>(),
                 arch["labels"].get<std::string>());
    }
    fmt::print("poses -> {}  ({:.2f} s)\n", poses_path.string(), summary["seconds"].get<double>());
  }
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  auto* cmd = app.add_subcommand("synth",
                                 "Generate a synthetic dental arch with ground-truth labels and tooth poses");
  cmd->add_option("-o,--output", args->output,
                  "Mesh file to write (.ply, .stl, .obj); labels go beside it as .json")
      ->required();
  cmd->add_option("--jaw", args->jaw, "upper, lower, or both (two files, in occlusion)")
      ->capture_default_str();
  cmd->add_option("--seed", args->options.seed, "Random seed; the same seed gives the same bytes")
      ->capture_default_str();
  cmd->add_option("--arch-form", args->form, "bonwill-hawley, parabola, ellipse, beta, catenary")
      ->capture_default_str();
  cmd->add_option("--intermolar-width", args->options.intermolar_width,
                  "Distance between the first molars' centres (mm); 0 = 47 upper, 42 lower");
  cmd->add_option("--tooth-scale", args->options.tooth_scale, "Scale of every tooth dimension")
      ->capture_default_str();
  cmd->add_option("--teeth", args->teeth, "Teeth per arch: 12, 14 or 16")->capture_default_str();
  cmd->add_option("--crowding", args->options.malocclusion.crowding, "Anterior crowding (mm of arch length)");
  cmd->add_option("--spacing", args->options.malocclusion.spacing, "Anterior spacing (mm, midline included)");
  cmd->add_option("--irregularity", args->options.malocclusion.irregularity,
                  "0..1: seeded random rotations, tips and displacements")
      ->capture_default_str();
  cmd->add_option("--missing", args->missing, "FDI numbers of missing teeth")->delimiter(',');
  cmd->add_option("--ectopic", args->ectopic, "FDI numbers of buccally erupted, high canines")
      ->delimiter(',');
  cmd->add_option("--rotate", args->rotate,
                  "FDI:DEG rotations about the long axis (+ mesial surface buccally)")
      ->delimiter(',');
  cmd->add_option("--tip", args->tip, "FDI:DEG angulations (+ crown mesially)")->delimiter(',');
  cmd->add_option("--torque", args->torque, "FDI:DEG inclinations (+ crown buccally)")->delimiter(',');
  cmd->add_option("--noise", args->options.noise, "Surface noise amplitude (mm)")->capture_default_str();
  cmd->add_option("--vertices", args->options.target_vertices, "Target vertex count per arch (10k..300k)")
      ->capture_default_str();
  cmd->add_flag("--open", args->open,
                "Open at the base like an intra-oral scan (default: closed plaster model)");
  cmd->add_option("--base-depth", args->options.base_depth,
                  "Base below the gum band (mm); 0 = 10 closed, 7 open");
  cmd->add_option("--labels", args->labels, "Labels file (default: the mesh path with .json)");
  cmd->add_option("--poses", args->poses, "Tooth poses file (default: the mesh path with .poses.json)");
  cmd->add_flag("--json", args->json, "Print a JSON summary");
  cmd->callback([args] { run(*args); });
}

}  // namespace orthoset::cli
