// orthoset render: pictures of meshes without a display (headless OpenGL, see docs/rendering.md).
#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/overlay.hpp"
#include "render/palette.hpp"
#include "render/renderer.hpp"
#include "render/scalar_field.hpp"

namespace orthoset::cli {
namespace {

struct RenderArgs {
  std::vector<std::string> meshes;
  std::vector<std::string> labels;
  std::vector<std::string> scalars;
  std::string view = "occlusal";
  std::string output;
  std::string size = "1600x1200";
  std::string jaw = "auto";
  std::string range;
  std::string title;
  double curvature_radius = 1.0;
  int samples = 1;
  bool outline = false;
  bool flat = false;
  bool flip_occlusal = false;
  bool no_legend = false;
  bool json = false;
};

Jaw jaw_from_name(const std::string& path) {
  std::string s = std::filesystem::path(path).filename().string();
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (s.find("upper") != std::string::npos || s.find("maxill") != std::string::npos) return Jaw::kUpper;
  if (s.find("lower") != std::string::npos || s.find("mandib") != std::string::npos) return Jaw::kLower;
  return Jaw::kUnknown;
}

std::pair<int, int> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(s.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 ||
      w > 16384 || h > 16384) {
    throw InvalidInput("--size '" + s + "' is not WIDTHxHEIGHT with 16..16384 px each (e.g. 1600x1200).");
  }
  return {w, h};
}

std::optional<std::pair<double, double>> parse_range(const std::string& s) {
  if (s.empty()) return std::nullopt;
  double lo = 0.0, hi = 0.0;
  if (std::sscanf(s.c_str(), "%lf,%lf", &lo, &hi) != 2 || !(hi > lo)) {
    throw InvalidInput("--range '" + s + "' is not MIN,MAX with MIN < MAX.");
  }
  return std::pair{lo, hi};
}

// CPU seconds of the whole process (all threads): on a busy machine a fairer measure than wall time.
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void run_render(const RenderArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json cpu;
  double cpu_mark = process_cpu_s();
  const auto lap = [&](const char* phase) {
    const double now = process_cpu_s();
    cpu[phase] = now - cpu_mark;
    cpu_mark = now;
  };
  const auto [width, height] = parse_size(a.size);
  const DentalView view = parse_dental_view(a.view);
  const auto range_override = parse_range(a.range);
  if (a.labels.size() > a.meshes.size()) {
    throw InvalidInput(
        fmt::format("{} label files for {} meshes: give at most one --labels per mesh, in order.",
                    a.labels.size(), a.meshes.size()));
  }
  if (a.scalars.size() > a.meshes.size()) {
    throw InvalidInput(
        fmt::format("{} scalar fields for {} meshes: give at most one --scalar per mesh, in order.",
                    a.scalars.size(), a.meshes.size()));
  }
  std::vector<Mesh> meshes;
  meshes.reserve(a.meshes.size());
  for (const auto& path : a.meshes) meshes.push_back(read_mesh(path));
  std::vector<ToothLabels> labels;
  for (size_t i = 0; i < a.labels.size(); ++i) {
    labels.push_back(read_labels(a.labels[i]));
    check_labels_match(labels.back(), meshes[i], a.labels[i], a.meshes[i]);
  }

  // The frame (and the camera) come from the first mesh, helped by its labels and jaw.
  ArchFrameOptions fo;
  if (!labels.empty()) fo.labels = labels[0].labels;
  if (a.jaw == "upper") {
    fo.jaw = Jaw::kUpper;
  } else if (a.jaw == "lower") {
    fo.jaw = Jaw::kLower;
  } else if (a.jaw == "auto") {
    fo.jaw = !labels.empty() && labels[0].jaw != Jaw::kUnknown ? labels[0].jaw : jaw_from_name(a.meshes[0]);
  } else {
    throw InvalidInput("--jaw '" + a.jaw + "': use upper, lower or auto.");
  }
  fo.flip_occlusal = a.flip_occlusal;
  lap("read");
  const ArchFrame frame = estimate_arch_frame(meshes[0], fo);

  Scene scene;
  std::vector<int> legend_labels;
  nlohmann::json scalar_info = nullptr;
  for (size_t i = 0; i < meshes.size(); ++i) {
    SceneMesh item(&meshes[i]);
    const std::string spec = i < a.scalars.size() ? a.scalars[i]
                             : (a.scalars.size() == 1 && is_builtin_scalar_field(a.scalars[0]))
                                 ? a.scalars[0]
                                 : std::string();
    if (!spec.empty()) {
      ScalarFieldOptions so;
      so.curvature_radius = a.curvature_radius;
      so.height_axis = frame.occlusal;
      so.mesh_path = a.meshes[i];
      const ScalarField field = load_scalar_field(spec, meshes[i], so);
      ScalarRange range = auto_range(field.values);
      if (range_override) {
        range.min = range_override->first;
        range.max = range_override->second;
        range.map = range.min < 0.0 && range.max > 0.0 ? ColorMap::kCoolWarm : ColorMap::kViridis;
      }
      if (!scene.color_bar) {
        scene.color_bar = ColorBar{range, field.title};
        scalar_info = {{"field", spec}, {"title", field.title}, {"min", range.min}, {"max", range.max}};
      }
      item.colors = scalar_colors(field.values, scene.color_bar->range);
    } else if (i < labels.size()) {
      item.colors = label_colors(labels[i].labels);
      legend_labels.insert(legend_labels.end(), labels[i].labels.begin(), labels[i].labels.end());
    }
    scene.meshes.push_back(std::move(item));
  }
  if (!a.no_legend && !legend_labels.empty()) scene.legend = label_legend(legend_labels);
  scene.caption = a.title;

  RenderOptions ro;
  ro.width = width;
  ro.height = height;
  ro.samples = a.samples;
  ro.outline = a.outline;
  ro.shading = a.flat ? Shading::kFlatColor : Shading::kLit;
  const Viewport vp = scene_viewport(scene, width, height);
  std::vector<const Mesh*> all;
  for (const Mesh& m : meshes) all.push_back(&m);
  const Camera camera = dental_camera(frame, view, all, static_cast<double>(vp.width) / vp.height);
  lap("prepare");
  Renderer renderer;
  lap("context");
  const Image image = renderer.render(scene, camera, ro);
  lap("render");
  write_png(image, a.output);
  lap("png");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto vec = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  if (a.json) {
    nlohmann::json j = {{"output", a.output},
                        {"width", width},
                        {"height", height},
                        {"view", to_string(view)},
                        {"jaw", frame.jaw == Jaw::kLower ? "lower" : "upper"},
                        {"frame_from_labels", frame.from_labels},
                        {"occlusal", vec(frame.occlusal)},
                        {"anterior", vec(frame.anterior)},
                        {"left", vec(frame.left)},
                        {"scalar", scalar_info},
                        {"renderer", renderer.gl_renderer()},
                        {"seconds", seconds},
                        {"process_cpu_seconds", cpu}};
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("wrote {} ({}x{}, {} view, {} jaw, axes from {}, {:.2f} s)\n", a.output, width, height,
               to_string(view), frame.jaw == Jaw::kLower ? "lower" : "upper",
               frame.from_labels ? "labels" : "geometry", seconds);
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render",
                                 "Render meshes to a PNG picture without a display (labels, scalar "
                                 "fields, standard dental views)");
  cmd->add_option("meshes", args->meshes, "Mesh files (STL, PLY, OBJ); several are drawn in one picture")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "Output PNG file")->required();
  cmd->add_option("--labels", args->labels, "Teeth3DS label JSON per mesh, in mesh order (FDI palette)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--scalar", args->scalars,
                  "Per-vertex field per mesh: curvature|mean-curvature|k-max|k-min|gaussian|height, ply:NAME "
                  "(a vertex property of the PLY) or a .json/.txt file of one value per vertex (a built-in "
                  "given once applies to every mesh)");
  cmd->add_option("--view", args->view, "occlusal | frontal | left | right")
      ->check(CLI::IsMember({"occlusal", "frontal", "left", "right"}))
      ->capture_default_str();
  cmd->add_option("--size", args->size, "Picture size WIDTHxHEIGHT in px")->capture_default_str();
  cmd->add_option("--jaw", args->jaw,
                  "upper | lower | auto (from the labels, else the file name, else upper)")
      ->check(CLI::IsMember({"upper", "lower", "auto"}))
      ->capture_default_str();
  cmd->add_option("--range", args->range, "Scalar range MIN,MAX (default: 2nd-98th percentile)");
  cmd->add_option("--curvature-radius", args->curvature_radius, "Curvature fit radius (mm)")
      ->capture_default_str();
  cmd->add_option("--samples", args->samples,
                  "Multisample anti-aliasing samples (4 looks best; 1 = cheap edge smoothing instead)")
      ->capture_default_str();
  cmd->add_option("--title", args->title, "Caption at the top-left corner");
  cmd->add_flag("--outline", args->outline, "Darken silhouettes and depth steps");
  cmd->add_flag("--flat", args->flat, "No lighting: exact palette colours");
  cmd->add_flag("--flip-occlusal", args->flip_occlusal, "Turn the estimated occlusal axis around");
  cmd->add_flag("--no-legend", args->no_legend, "No label legend");
  cmd->add_flag("--json", args->json, "Print what was drawn as JSON");
  cmd->callback([args] { run_render(*args); });
}

}  // namespace orthoset::cli
