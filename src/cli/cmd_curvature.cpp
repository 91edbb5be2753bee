// orthoset curvature IN OUT.ply: per-vertex curvature, written as a colour-mapped PLY.
#include <fmt/core.h>

#include <algorithm>
#include <memory>

#include "commands.hpp"
#include "json_output.hpp"
#include "orthoset/geometry/colormap.hpp"
#include "orthoset/geometry/curvature.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "progress_bar.hpp"

namespace orthoset::cli {
namespace {

struct CurvatureArgs {
  std::string in, out, quantity = "kmin";
  double radius = 1.0;
  double range = 0.0;
  bool json = false;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void run_curvature(const CurvatureArgs& a) {
  Mesh mesh = read_mesh(a.in);
  Curvature k;
  {
    ProgressBar bar;
    k = principal_curvature(mesh, {.radius = a.radius, .progress = bar.callback()});
  }
  std::vector<double> values;
  if (a.quantity == "kmin") values = k.k_min;
  if (a.quantity == "kmax") values = k.k_max;
  if (a.quantity == "mean") values = k.mean();
  if (a.quantity == "gaussian") values = k.gaussian();
  const double range = a.range > 0.0 ? a.range : abs_quantile(values, 0.95);
  mesh.colors = colorize_diverging(values, range);
  mesh.normals.clear();
  write_mesh(mesh, a.out, {.format = MeshFormat::kPly});
  const double p05 = quantile(values, 0.05), p50 = quantile(values, 0.5), p95 = quantile(values, 0.95);
  const char* unit = a.quantity == "gaussian" ? "1/mm²" : "1/mm";
  if (a.json) {
    print_json({{"input", a.in},
                {"output", a.out},
                {"quantity", a.quantity},
                {"unit", unit},
                {"radius_mm", a.radius},
                {"vertices", mesh.num_vertices()},
                {"color_range", range},
                {"p05", p05},
                {"median", p50},
                {"p95", p95}});
    return;
  }
  fmt::print("{} over a {:.2f} mm neighbourhood: 5% {:+.4f}, median {:+.4f}, 95% {:+.4f} {}\n", a.quantity,
             a.radius, p05, p50, p95, unit);
  fmt::print("wrote {} (blue = -{:.3g}, white = 0, red = +{:.3g} {})\n", a.out, range, range, unit);
}

}  // namespace

void add_curvature_command(CLI::App& app) {
  auto args = std::make_shared<CurvatureArgs>();
  auto* cmd = app.add_subcommand(
      "curvature",
      "Compute per-vertex curvature and write it as a colour-mapped PLY (blue concave, red convex)");
  cmd->add_option("IN", args->in, "Input mesh (STL, PLY or OBJ)")->required();
  cmd->add_option("OUT", args->out, "Output PLY with per-vertex colours")->required();
  cmd->add_option("--radius,-r", args->radius, "Neighbourhood radius of the surface fit (mm)")
      ->default_val(1.0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--quantity,-q", args->quantity,
                  "kmin (default: grooves stand out), kmax, mean or gaussian")
      ->default_val("kmin")
      ->check(CLI::IsMember({"kmin", "kmax", "mean", "gaussian"}));
  cmd->add_option("--range", args->range,
                  "Value mapped to full blue/red; 0 uses the 95th percentile of |value|")
      ->default_val(0.0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args->json, "Print a JSON summary");
  cmd->callback([args] { run_curvature(*args); });
}

}  // namespace orthoset::cli
