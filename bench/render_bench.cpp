// Renderer benchmarks. Goal (issue 3): a 1600x1200 picture of a 300k-triangle mesh in under a second on
// 2 cores, software rasterisation (llvmpipe), PNG written. Run: build/release/bench/bench_render
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <filesystem>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/palette.hpp"
#include "render/renderer.hpp"

namespace {

using namespace orthoset;

// A wavy, arch-sized height field (60 x 45 mm) of 2 n^2 triangles with per-vertex label-like colours.
Mesh wavy_grid(int n) {
  Mesh m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = 60.0 * i / n - 30.0, y = 45.0 * j / n - 22.5;
      m.positions.emplace_back(x, y, 2.0 * std::sin(x * 0.6) * std::cos(y * 0.5));
      m.colors.push_back(fdi_color(10 * (1 + (i * 4 / (n + 1))) + 1 + (j * 8 / (n + 1))));
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.faces.push_back({a, a + 1, a + n + 2});
      m.faces.push_back({a, a + n + 2, a + n + 1});
    }
  }
  return m;
}

// CPU seconds of the whole process (all threads, llvmpipe's rasteriser threads included). On a shared
// machine wall time also counts waiting for a core; per-iteration process CPU / 2 is the wall time an
// idle 2-core machine needs at best, and the main thread's CPU time ("CPU" column) a lower bound too.
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const Mesh& mesh300k() {
  static const Mesh m = wavy_grid(388);  // 301,088 triangles
  return m;
}

Camera camera_for(const Mesh& m, const RenderOptions& o) {
  return dental_camera(ArchFrame{}, DentalView::kOcclusal, {&m}, static_cast<double>(o.width) / o.height);
}

RenderOptions options(int samples, bool outline, bool smooth = true) {
  RenderOptions o;
  o.samples = samples;
  o.outline = outline;
  o.smooth_edges = smooth;
  return o;
}

// Render + read back into an Image, context reused (the GUI's and a batch's case).
void BM_Render1600x1200_300k(benchmark::State& state) {
  const Mesh& m = mesh300k();
  Renderer renderer;
  Scene scene;
  scene.meshes.push_back({&m});
  const RenderOptions o = options(static_cast<int>(state.range(0)), state.range(1) != 0, state.range(2) != 0);
  const Camera cam = camera_for(m, o);
  benchmark::DoNotOptimize(renderer.render(scene, cam, o).rgb.data());  // shader variants compiled
  const double cpu0 = process_cpu_s();
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene, cam, o).rgb.data());
  state.counters["process_cpu_ms"] = 1e3 * (process_cpu_s() - cpu0) / static_cast<double>(state.iterations());
  state.counters["triangles"] = m.num_faces();
  state.SetLabel(renderer.gl_renderer());
}
BENCHMARK(BM_Render1600x1200_300k)
    ->ArgNames({"samples", "outline", "smooth"})
    ->Args({1, 0, 0})
    ->Args({1, 0, 1})
    ->Args({1, 1, 1})
    ->Args({4, 0, 0})
    ->Args({4, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What `orthoset render` pays besides reading the mesh: context creation, first render (shader
// compilation, framebuffer allocation), PNG file. Arg: samples (1 = edge smoothing, the default).
void BM_RenderToPng1600x1200_300k(benchmark::State& state) {
  const Mesh& m = mesh300k();
  Scene scene;
  scene.meshes.push_back({&m});
  const RenderOptions o = options(static_cast<int>(state.range(0)), true);
  const Camera cam = camera_for(m, o);
  const auto path = std::filesystem::temp_directory_path() / "orthoset_render_bench.png";
  const double cpu0 = process_cpu_s();
  for (auto _ : state) render_to_png(scene, cam, path, o);
  state.counters["process_cpu_ms"] = 1e3 * (process_cpu_s() - cpu0) / static_cast<double>(state.iterations());
  std::filesystem::remove(path);
}
BENCHMARK(BM_RenderToPng1600x1200_300k)
    ->ArgName("samples")
    ->Arg(1)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_ContextCreation(benchmark::State& state) {
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    Renderer r;
    benchmark::DoNotOptimize(&r);
  }
  state.counters["process_cpu_ms"] = 1e3 * (process_cpu_s() - cpu0) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ContextCreation)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WritePng1600x1200(benchmark::State& state) {
  const Mesh& m = mesh300k();
  Renderer renderer;
  Scene scene;
  scene.meshes.push_back({&m});
  const RenderOptions o = options(4, false);
  const Image img = renderer.render(scene, camera_for(m, o), o);
  const auto path = std::filesystem::temp_directory_path() / "orthoset_png_bench.png";
  PngOptions po;
  po.compression = static_cast<int>(state.range(0));
  for (auto _ : state) write_png(img, path, po);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_WritePng1600x1200)
    ->ArgName("zlib")
    ->Arg(1)
    ->Arg(3)
    ->Arg(6)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
