// orthoset synth: time to synthesize one labelled arch at a target vertex count (issue: 100k vertices
// in a few seconds on 2 cores). Counters: vertices, voxel size (mm).
#include <benchmark/benchmark.h>

#include "orthoset/synth/arch_synth.hpp"

namespace {

void BM_SynthUpperClosed(benchmark::State& state) {
  orthoset::SynthOptions o;
  o.seed = 1;
  o.target_vertices = static_cast<int>(state.range(0));
  int vertices = 0;
  double voxel = 0;
  for (auto _ : state) {
    const orthoset::SynthArch a = orthoset::synthesize_arch(orthoset::Jaw::kUpper, o);
    vertices = a.mesh.num_vertices();
    voxel = a.voxel_size;
    benchmark::DoNotOptimize(a.labels.labels.data());
  }
  state.counters["vertices"] = vertices;
  state.counters["voxel_mm"] = voxel;
}
BENCHMARK(BM_SynthUpperClosed)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(300000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_SynthPairInOcclusion(benchmark::State& state) {
  orthoset::SynthOptions o;
  o.seed = 1;
  o.target_vertices = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const orthoset::SynthOcclusion r = orthoset::synthesize_occlusion(o);
    benchmark::DoNotOptimize(r.upper.mesh.positions.data());
  }
}
BENCHMARK(BM_SynthPairInOcclusion)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
