// Segmentation speed (targets of issue 4, on the developers' 2-core machine):
//   automatic segmentation of a 16k-face scan < 0.5 s, of a 200k-face scan < 3 s (whole pipeline:
//   topology, curvature, feature region, thinning, arch frame, seeds, growing, numbering);
//   one paint stroke or seed change re-segments (incrementally) in < 30 ms.
// Scans come from ../shared/data; a benchmark whose scan is absent reports an error and is skipped.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/welding.hpp"

namespace {

namespace fs = std::filesystem;
using namespace orthoset;

const fs::path kShared = ORTHOSET_SHARED_DIR;
const fs::path kSmall = kShared / "data" / "scans" / "iosseg-065-lower.ply";         // 16000 faces
const fs::path kLarge = kShared / "data" / "unlabeled" / "osstem-temp-unknown.ply";  // 213309 faces

bool load(const fs::path& p, Mesh& m, benchmark::State& state) {
  if (!fs::exists(p)) {
    state.SkipWithError(("missing " + p.string()).c_str());
    return false;
  }
  m = weld_duplicate_vertices(read_mesh(p)).mesh;
  return true;
}

void BM_AutomaticSegmentation(benchmark::State& state, const fs::path& path) {
  Mesh m;
  if (!load(path, m, state)) return;
  for (auto _ : state) {
    ToothSegmenter seg(m);
    const AutomaticResult r = segment_automatically(seg);
    benchmark::DoNotOptimize(r.teeth);
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
}
BENCHMARK_CAPTURE(BM_AutomaticSegmentation, scan16k, kSmall)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AutomaticSegmentation, scan200k, kLarge)->Unit(benchmark::kMillisecond)->Iterations(2);

// One paint stroke (2 mm brush on a tooth's outline), re-segmented incrementally; then its undo.
void BM_PaintStroke(benchmark::State& state, const fs::path& path) {
  Mesh m;
  if (!load(path, m, state)) return;
  ToothSegmenter seg(m);
  segment_automatically(seg);
  const int v = seg.seeds().at(seg.seeds().size() / 2).vertex;
  const PaintStroke stroke{seg.mesh().positions[static_cast<size_t>(v)], 2.0, PaintMode::kAdd};
  for (auto _ : state) {
    seg.paint(stroke);
    seg.undo_paint();
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
  state.counters["ops_per_iter"] = 2;
}
BENCHMARK_CAPTURE(BM_PaintStroke, scan16k, kSmall)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaintStroke, scan200k, kLarge)->Unit(benchmark::kMillisecond);

// One seed moved to a neighbouring vertex and back (two incremental re-segmentations per iteration).
void BM_MoveSeed(benchmark::State& state, const fs::path& path) {
  Mesh m;
  if (!load(path, m, state)) return;
  ToothSegmenter seg(m);
  segment_automatically(seg);
  const int i = static_cast<int>(seg.seeds().size() / 2);
  const int v = seg.seeds()[static_cast<size_t>(i)].vertex;
  const int w = seg.topology().vertex_neighbors(v)[0];
  for (auto _ : state) {
    seg.move_seed(i, w);
    seg.move_seed(i, v);
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
  state.counters["ops_per_iter"] = 2;
}
BENCHMARK_CAPTURE(BM_MoveSeed, scan16k, kSmall)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MoveSeed, scan200k, kLarge)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
