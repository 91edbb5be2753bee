// orthoset deform: apply tooth poses to a segmented arch, deform the gum, write the stage model.
//
//   orthoset deform CASE [--arch upper|lower] [--poses POSES.json] -o OUT.stl
//   orthoset deform SCAN.ply --labels LABELS.json --poses POSES.json -o OUT.stl
//            [--method rbf|biharmonic|harmonic|none] [--papilla MM] [--border-follow MM]
//            [--no-blend-anchors] [--base MM] [--json]
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "orthoset/caseio/case.hpp"
#include "orthoset/gum/blend_anchors.hpp"
#include "orthoset/gum/gum_deformer.hpp"
#include "orthoset/gum/harmonic_morph.hpp"
#include "orthoset/gum/morph_quality.hpp"
#include "orthoset/gum/papilla.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/gum/stage_model.hpp"
#include "orthoset/gum/untangle.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/teeth/poses.hpp"
#include "orthoset/teeth/solid_check.hpp"
#include "orthoset/teeth/tooth_frame.hpp"
#include "orthoset/teeth/weld_labels.hpp"

namespace orthoset::cli {
namespace {

struct DeformArgs {
  std::string input, labels, poses, output, arch, method = "rbf";
  double papilla = 3.5;        // mm
  double border_follow = 0.0;  // mm
  bool no_blend_anchors = false;
  std::optional<double> base_height;
  bool json = false;
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void run_deform(const DeformArgs& args) {
  namespace fs = std::filesystem;
  Mesh arch;
  ToothLabels labels;
  ToothPoses poses;
  if (fs::is_directory(args.input)) {
    // Case form: the arch named by --arch, or the case's only labelled one; poses from --poses (a file
    // or a document of the case) or the case's tooth_poses document.
    Case c = load_case(args.input);
    std::optional<ArchData>* chosen = nullptr;
    if (args.arch == "upper" || args.arch == "lower") {
      chosen = args.arch == "upper" ? &c.upper : &c.lower;
      if (!*chosen || !(*chosen)->labels)
        throw InvalidInput(
            fmt::format("{}: the case has no segmented {} arch (run orthoset segment SCAN -o {})", args.input,
                        args.arch, args.input));
    } else {
      const bool upper = c.upper && c.upper->labels, lower = c.lower && c.lower->labels;
      if (upper && lower)
        throw InvalidInput(fmt::format(
            "{}: the case has a segmented upper and lower arch; choose one with --arch", args.input));
      if (!upper && !lower)
        throw InvalidInput(fmt::format("{}: the case has no segmented arch (run orthoset segment SCAN -o {})",
                                       args.input, args.input));
      chosen = upper ? &c.upper : &c.lower;
    }
    arch = std::move((*chosen)->scan);
    labels = std::move(*(*chosen)->labels);
    const std::string document = args.poses.empty() ? std::string("tooth_poses") : args.poses;
    if (!args.poses.empty() && fs::is_regular_file(args.poses)) {
      poses = read_poses(args.poses);
    } else if (const auto it = c.documents.find(document); it != c.documents.end()) {
      poses = parse_poses(it->second.dump(), (fs::path(args.input) / ("document " + document)).string());
    } else {
      throw InvalidInput(fmt::format("{}: no tooth poses: '{}' is neither a file nor a document of the case",
                                     args.input, document));
    }
  } else {
    if (args.labels.empty())
      throw InvalidInput(fmt::format("{}: --labels is required with a scan file", args.input));
    if (args.poses.empty())
      throw InvalidInput(fmt::format("{}: --poses is required with a scan file", args.input));
    arch = read_mesh(args.input);
    labels = read_labels(args.labels);
    check_labels_match(labels, arch, args.labels, args.input);
    poses = read_poses(args.poses);
  }
  // Scans that store seams as duplicate vertices (the `alsh` scans) are welded first, labels carried.
  if (WeldedArch w = weld_labelled_arch(arch, labels.labels); w.merged > 0) {
    arch = std::move(w.mesh);
    labels.labels = std::move(w.labels);
  }

  const auto t0 = std::chrono::steady_clock::now();
  // Papillae widened (the strip between touching crowns folds otherwise), then the scan's own gum
  // self-intersections relaxed away: both before the precompute, so every stage shares them.
  const ArchParts cut = extract_parts(arch, labels.labels);
  const ArchParts parts = widen_papillae(arch, cut, args.papilla);
  const UntangleResult untangled = untangle_gum(arch, parts);
  const ArchFrames frames = tooth_frames(arch, parts);
  std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
  for (const auto& [fdi, motion] : poses) {
    size_t t = 0;
    while (t < parts.teeth.size() && parts.teeth[t].fdi != fdi) ++t;
    if (t == parts.teeth.size()) {
      throw InvalidInput(
          fmt::format("{}: tooth {} is not in the segmentation of {}", args.poses, fdi, args.input));
    }
    motions[t] = motion.to_isometry(frames.teeth[t].origin);
  }
  // The base plane and its trim surface come from the rest arch, so every stage shares them.
  std::optional<BasePlane> plane;
  if (args.base_height) {
    BaseOptions bo;
    bo.height = *args.base_height;
    // From the cut as is (its crowns are never trimmed, its occlusal axis does not depend on the widening).
    plane = base_plane(arch, cut, tooth_frames(arch, cut).occlusal, bo);
  }
  GumWeights weights;
  size_t num_blend_anchors = 0;
  const std::vector<char> border_flags = scan_border_flags(arch);  // shared by the set-up steps
  if (args.method == "rbf") {
    RbfMorphOptions ro;
    ro.border_follow_distance = args.border_follow;
    ro.border_flags = border_flags;
    // The handed-over crown parts follow their own tooth in part, the gum by a close border falls straight.
    // (A border that follows its tooth has no straight fall to it: no border anchors then.)
    BlendAnchorOptions bo;
    bo.border_flags = border_flags;
    if (args.border_follow > 0) bo.border_gap = 0;
    if (!args.no_blend_anchors) ro.blend_anchors = gum_blend_anchors(arch, cut, parts, bo);
    num_blend_anchors = ro.blend_anchors.size();
    weights = rbf_gum_weights(arch, parts, ro);
  } else if (args.method == "none") {
    // The teeth move, the gum stays: the "without gum deformation" picture (the seam tears open).
    weights =
        gather_weights(Vec3::Zero(), {}, static_cast<int>(parts.teeth.size()), 1.0, [](size_t, double*) {});
  } else {
    HarmonicMorphOptions o;
    o.order = args.method == "harmonic" ? 1 : 2;
    weights = harmonic_gum_weights(arch, parts, o);
  }
  // The morph, then per update: a move whose margin passes (nearly) the fixed border releases the border near
  // that tooth (the RBF's border release; docs/gum.md, gum7), and the folds left are relaxed locally.
  GumDeformerOptions go;
  go.border_flags = border_flags;
  GumDeformer deformer(arch, parts, std::move(weights), go);
  const GumMorph& morph = deformer.morph();
  const double precompute_s = seconds_since(t0);
  std::vector<Vec3> moved(arch.positions.size());
  const auto t1 = std::chrono::steady_clock::now();
  const GumUpdateResult updated = deformer.update(motions, moved);
  const double update_s = seconds_since(t1);
  const MoveFeasibility& feasible = updated.fixed_border;
  const FoldRelaxResult& relaxed = updated.relax;
  const int infeasible_fdi =
      feasible.feasible ? 0 : parts.teeth[static_cast<size_t>(feasible.worst.tooth)].fdi;
  // The cut edge that a release moved: per released tooth, its border vertices and how far each moved (mm).
  nlohmann::json releases = nlohmann::json::array();
  for (const ReleasedBorder& b : updated.released) {
    nlohmann::json vertices = nlohmann::json::array();
    for (int v : deformer.released_border(b.tooth)) {
      const double shift = (moved[static_cast<size_t>(v)] - arch.positions[static_cast<size_t>(v)]).norm();
      if (shift > 0.0) vertices.push_back({{"vertex", v}, {"shift_mm", shift}});
    }
    releases.push_back({{"tooth", parts.teeth[static_cast<size_t>(b.tooth)].fdi},
                        {"pass_fixed", b.fixed.pass},
                        {"band_mm", b.fixed.band},
                        {"advance_mm", b.fixed.toward},
                        {"share", b.share},
                        {"pass_released", b.released.pass},
                        {"border_vertices_moved", b.border_vertices},
                        {"max_shift_mm", b.max_shift},
                        {"vertices", std::move(vertices)}});
  }

  // The stage model; with a base, its trim figures too (add_flat_base is what assemble_stage_model runs).
  std::optional<FlatBase> based;
  if (plane) based = add_flat_base(assemble_stage_model(arch, moved, std::nullopt), *plane);
  const Mesh stage = based ? std::move(based->mesh) : assemble_stage_model(arch, moved, std::nullopt);
  const SolidCheck check = check_solid(stage);
  const MorphQuality quality = morph_quality(arch, parts, moved);
  write_mesh(stage, args.output);

  if (args.json) {
    nlohmann::json j = {
        {"output", args.output},
        {"method", args.method},
        {"teeth", parts.teeth.size()},
        {"teeth_moved", poses.size()},
        {"dropped_labels", parts.dropped},
        {"free_gum_vertices", morph.num_free_gum_vertices()},
        {"papilla_mm", args.papilla},
        {"border_follow_mm", args.border_follow},
        {"blend_anchor_candidates", num_blend_anchors},
        {"untangled",
         {{"intersections_before", untangled.intersections_before},
          {"intersections_after", untangled.intersections_after},
          {"moved_vertices", untangled.moved_vertices},
          {"max_displacement_mm", untangled.max_displacement}}},
        {"precompute_s", precompute_s},
        {"update_s", update_s},
        {"base_height_mm", plane ? nlohmann::json(plane->height) : nlohmann::json(nullptr)},
        {"base", based ? nlohmann::json{{"trimmed_faces", based->trimmed_faces},
                                        {"dropped_faces", based->dropped_faces},
                                        {"loops", based->loops},
                                        {"smoothed_wall", based->smoothed_wall},
                                        {"max_snap_mm", based->max_snap},
                                        {"min_crown_clearance_mm", plane->min_crown_clearance}}
                       : nlohmann::json(nullptr)},
        {"fold_relax",
         {{"flipped_before", relaxed.flipped_before},
          {"flipped_after", relaxed.flipped_after},
          {"relaxed_vertices", relaxed.relaxed_vertices},
          {"crossings_after", relaxed.crossings_after + updated.crossings_left}}},
        {"border_feasibility",
         {{"feasible", feasible.feasible},
          {"tooth", feasible.worst.tooth >= 0
                        ? nlohmann::json(parts.teeth[static_cast<size_t>(feasible.worst.tooth)].fdi)
                        : nlohmann::json(nullptr)},
          {"pass", feasible.worst.pass},
          {"band_mm", feasible.worst.band},
          {"advance_mm", feasible.worst.toward},
          {"feasible_after_release", updated.feasible}}},
        {"border_release", releases},
        {"quality",
         {{"flipped_faces", quality.flipped_faces},
          {"flipped_bridge_faces", quality.flipped_bridge_faces},
          {"max_dihedral_change_deg", quality.max_dihedral_change_deg},
          {"p99_dihedral_change_deg", quality.p99_dihedral_change_deg},
          {"max_stretch", quality.max_stretch},
          {"max_gum_displacement_mm", quality.max_gum_displacement}}},
        {"solid",
         {{"manifold", check.manifold},
          {"closed", check.closed},
          {"outward", check.outward},
          {"self_intersections", check.self_intersections},
          {"volume_mm3", check.volume},
          {"watertight", check.watertight()}}}};
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print(
        "{}: {} teeth ({} moved), gum morph {} ({} free gum vertices, precompute {:.3f} s, update {:.2f} "
        "ms)\n",
        args.output, parts.teeth.size(), poses.size(), args.method, morph.num_free_gum_vertices(),
        precompute_s, update_s * 1e3);
    if (untangled.intersections_before > 0) {
      fmt::print(
          "scan repair: {} gum self-intersections relaxed to {} ({} vertices moved, at most {:.2f} mm)\n",
          untangled.intersections_before, untangled.intersections_after, untangled.moved_vertices,
          untangled.max_displacement);
    }
    if (based) {
      fmt::print("base: {:.1f} mm high, border strip trimmed ({} faces cut, {} dropped){}\n", plane->height,
                 based->trimmed_faces, based->dropped_faces,
                 plane->min_crown_clearance < 0
                     ? ", the cut follows a crown margin where the scan ends under it"
                     : "");
    }
    if (relaxed.flipped_before > 0) {
      fmt::print("gum folds relaxed: {} flipped faces to {} ({} vertices moved)\n", relaxed.flipped_before,
                 relaxed.flipped_after, relaxed.relaxed_vertices);
    }
    if (const int crossings = relaxed.crossings_after + updated.crossings_left; crossings > 0) {
      fmt::print("gum left crossing itself near the relaxed folds: {} face pairs\n", crossings);
    }
    for (const ReleasedBorder& b : updated.released) {
      fmt::print(
          "tooth {}: the scan border fixed cannot take this move (its margin advances {:.2f} mm toward the "
          "cut "
          "edge {:.2f} mm away, more than 90 % of the gum between them): the cut edge near it follows the "
          "tooth, {} border vertices moved by up to {:.2f} mm (--json lists them)\n",
          parts.teeth[static_cast<size_t>(b.tooth)].fdi, b.fixed.toward, b.fixed.band, b.border_vertices,
          b.max_shift);
    }
    if (!updated.feasible) {
      fmt::print(
          "tooth {}: this move is not feasible with the scan border fixed: its margin advances {:.2f} mm "
          "toward the cut edge {:.2f} mm away, more than 90 % of the gum between them, which folds there "
          "(or folds over itself); --border-follow 6 lets the border follow\n",
          infeasible_fdi, feasible.worst.toward, feasible.worst.band);
    }
    fmt::print("gum: {} flipped faces, worst dihedral change {:.1f} deg, max stretch {:.2f}\n",
               quality.flipped_faces, quality.max_dihedral_change_deg, quality.max_stretch);
    fmt::print("stage model: {}{}\n", check.watertight() ? "watertight" : "NOT watertight",
               check.watertight() ? ""
                                  : fmt::format(" (manifold {}, closed {}, {} self-intersections)",
                                                check.manifold, check.closed, check.self_intersections));
  }
  if (plane && !check.watertight()) {
    throw CheckFailed(fmt::format("{}: the stage model with base is not a watertight solid", args.output));
  }
}

}  // namespace

void add_deform_command(CLI::App& app) {
  auto args = std::make_shared<DeformArgs>();
  auto* cmd =
      app.add_subcommand("deform", "Move teeth by their poses, deform the gum and write the stage model");
  cmd->add_option("input", args->input, "Case folder, or a scan (PLY/STL/OBJ) with --labels")->required();
  cmd->add_option("--arch", args->arch, "upper or lower: the arch of a case that has both")
      ->check(CLI::IsMember({"upper", "lower"}));
  cmd->add_option("--labels", args->labels, "Per-vertex FDI labels (Teeth3DS JSON) of the scan");
  cmd->add_option(
      "--poses", args->poses,
      "Tooth poses JSON file, or the name of a case document (default: the case's tooth_poses document)");
  cmd->add_option("-o,--output", args->output, "Stage model to write (.stl, .ply, .obj)")->required();
  cmd->add_option("--method", args->method,
                  "Gum morph: rbf (default), biharmonic, harmonic, or none (the gum stays: tears)")
      ->check(CLI::IsMember({"biharmonic", "harmonic", "rbf", "none"}));
  cmd->add_option("--papilla", args->papilla,
                  "Widen the interdental papillae: crown faces this close to a neighbour's margin join the "
                  "gum (mm, default 3.5; 0 keeps the cut as it is)")
      ->check(CLI::Range(0.0, 5.0));
  cmd->add_option("--border-follow", args->border_follow,
                  "RBF: the scan border this close to a margin follows its tooth in part instead of staying "
                  "fixed (mm, default 0 = fixed; see docs/gum.md)")
      ->check(CLI::Range(0.0, 20.0));
  cmd->add_flag(
      "--no-blend-anchors", args->no_blend_anchors,
      "RBF: no blend anchors on the handed-over crown parts and by a close border (the set-up before "
      "gum5: handed-over crown parts bend with the gum, see docs/gum.md)");
  cmd->add_option("--base", args->base_height, "Add a flat base this high below the margins (mm, 13-19)")
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_flag("--json", args->json, "Print the result as JSON");
  cmd->callback([args] { run_deform(*args); });
}

}  // namespace orthoset::cli
