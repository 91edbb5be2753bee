// Curvature (and scan repair) speed: a generated 200k-vertex surface at full-scan density, and the
// full-resolution scan ../shared/data/unlabeled/osstem-temp-unknown.ply when it is there.
// Target: principal_curvature on a 200k-vertex scan in well under a second on 2 cores.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/repair/repair.hpp"

namespace {

using orthoset::Mesh;

// A bumpy torus the size of an arch (ring 30 mm, tube 8 mm), 800 x 250 = 200k vertices, edges
// 0.2-0.3 mm like an intra-oral scan at full resolution.
const Mesh& surface_200k() {
  static const Mesh m = [] {
    Mesh t;
    const int n_phi = 800, n_theta = 250;
    const double big_r = 30.0, small_r = 8.0, pi = std::numbers::pi;
    for (int i = 0; i < n_phi; ++i) {
      for (int j = 0; j < n_theta; ++j) {
        const double phi = 2 * pi * i / n_phi, theta = 2 * pi * j / n_theta;
        const double r = small_r + 0.8 * std::sin(14 * phi) * std::cos(3 * theta);  // tooth-sized bumps
        const double rr = big_r + r * std::cos(theta);
        t.positions.emplace_back(rr * std::cos(phi), rr * std::sin(phi), r * std::sin(theta));
      }
    }
    auto id = [&](int i, int j) { return (i % n_phi) * n_theta + j % n_theta; };
    for (int i = 0; i < n_phi; ++i) {
      for (int j = 0; j < n_theta; ++j) {
        t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
    return t;
  }();
  return m;
}

const Mesh* osstem_scan() {
  static const Mesh m = [] {
    const auto p =
        std::filesystem::path(ORTHOSET_SHARED_DIR) / "data" / "unlabeled" / "osstem-temp-unknown.ply";
    return std::filesystem::exists(p) ? orthoset::read_mesh(p) : Mesh{};
  }();
  return m.empty() ? nullptr : &m;
}

void run_curvature(benchmark::State& state, const Mesh& m) {
  const double radius = static_cast<double>(state.range(0)) / 10.0;  // mm
  for (auto _ : state) {
    const auto k = orthoset::principal_curvature(m, {.radius = radius});
    benchmark::DoNotOptimize(k.k_min.data());
  }
  state.counters["vertices"] = m.num_vertices();
  state.counters["radius_mm"] = radius;
  state.counters["vertices_per_s"] = benchmark::Counter(static_cast<double>(m.num_vertices()),
                                                        benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Curvature_Generated200k(benchmark::State& state) {
  run_curvature(state, surface_200k());
}
BENCHMARK(BM_Curvature_Generated200k)
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_Curvature_OsstemScan(benchmark::State& state) {
  const Mesh* m = osstem_scan();
  if (!m) {
    state.SkipWithError("../shared/data/unlabeled/osstem-temp-unknown.ply absent");
    return;
  }
  run_curvature(state, *m);
}
BENCHMARK(BM_Curvature_OsstemScan)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_Repair_OsstemScan(benchmark::State& state) {
  const Mesh* m = osstem_scan();
  if (!m) {
    state.SkipWithError("../shared/data/unlabeled/osstem-temp-unknown.ply absent");
    return;
  }
  for (auto _ : state) {
    Mesh copy = *m;
    const auto r = orthoset::repair_mesh(copy, {.min_component_faces = 100, .max_hole_perimeter = 5.0});
    benchmark::DoNotOptimize(r.after.components);
  }
  state.counters["faces"] = m->num_faces();
}
BENCHMARK(BM_Repair_OsstemScan)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
