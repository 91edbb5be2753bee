// Mesh core benchmarks: connectivity build on a subdivided sphere.
#include <benchmark/benchmark.h>

#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"

namespace {

orthoset::Mesh grid(int n) {
  orthoset::Mesh m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(i, j, 0.1 * std::sin(i * 0.3) * std::cos(j * 0.2));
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

void BM_TopologyBuild(benchmark::State& state) {
  const orthoset::Mesh m = grid(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    orthoset::MeshTopology topo(m);
    benchmark::DoNotOptimize(topo.num_edges());
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
}
BENCHMARK(BM_TopologyBuild)->Arg(100)->Arg(387)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
