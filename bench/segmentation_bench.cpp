// Segmentation speed (targets of issue 4, on the developers' 2-core machine):
//   automatic segmentation of a 16k-face scan < 0.5 s, of a 200k-face scan < 3 s (whole pipeline:
//   topology, curvature, feature region, thinning, arch frame, seeds, growing, numbering);
//   one paint stroke or seed change re-segments (incrementally) in < 30 ms.
// Scans come from ../shared/data; a benchmark whose scan is absent reports an error and is skipped.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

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

// One paint stroke (2 mm brush on a tooth's outline, nearest its seed), re-segmented incrementally
// (timed); then its undo (not timed). `relabelled` counts the vertices the stroke changes.
void BM_PaintStroke(benchmark::State& state, const fs::path& path, PaintMode mode) {
  Mesh m;
  if (!load(path, m, state)) return;
  ToothSegmenter seg(m);
  segment_automatically(seg);
  // The outline vertex of the middle seed's tooth nearest to its seed.
  const ToothSeed seed = seg.seeds().at(seg.seeds().size() / 2);
  const Vec3 at = seg.mesh().positions[static_cast<size_t>(seed.vertex)];
  int v = seed.vertex;
  double best = 1e30;
  for (int u = 0; u < seg.mesh().num_vertices(); ++u) {
    if (seg.labels()[static_cast<size_t>(u)] != seg.labels()[static_cast<size_t>(seed.vertex)]) continue;
    bool outline = false;
    for (int w : seg.topology().vertex_neighbors(u))
      outline = outline || seg.labels()[static_cast<size_t>(w)] != seg.labels()[static_cast<size_t>(u)];
    const double d = (seg.mesh().positions[static_cast<size_t>(u)] - at).squaredNorm();
    if (outline && d < best) best = d, v = u;
  }
  const PaintStroke stroke{seg.mesh().positions[static_cast<size_t>(v)], 2.0, mode};
  // How much the stroke changes (so a stroke that changes nothing cannot pass for a fast one).
  const std::vector<int> before = seg.labels();
  seg.paint(stroke);
  int relabelled = 0, to_gingiva = 0;
  for (size_t u = 0; u < before.size(); ++u) {
    relabelled += seg.labels()[u] != before[u] ? 1 : 0;
    to_gingiva += seg.labels()[u] != before[u] && seg.labels()[u] == 0 ? 1 : 0;
  }
  seg.undo_paint();
  if (seg.labels() != before) state.SkipWithError("undo did not restore the labels");
  for (auto _ : state) {  // the stroke only: its undo (an exact restore, not timed) follows untimed
    seg.paint(stroke);
    state.PauseTiming();
    seg.undo_paint();
    state.ResumeTiming();
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
  state.counters["ops_per_iter"] = 1;
  state.counters["relabelled"] = relabelled;
  state.counters["to_gingiva"] = to_gingiva;
}
BENCHMARK_CAPTURE(BM_PaintStroke, scan16k, kSmall, PaintMode::kAdd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaintStroke, scan200k, kLarge, PaintMode::kAdd)->Unit(benchmark::kMillisecond);
// The same with an erasing stroke: the groove's wall is taken away there, the tooth floods on.
BENCHMARK_CAPTURE(BM_PaintStroke, scan16k_erase, kSmall, PaintMode::kErase)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaintStroke, scan200k_erase, kLarge, PaintMode::kErase)->Unit(benchmark::kMillisecond);

// One seed moved and back (two incremental re-segmentations per iteration): to a neighbouring vertex
// (`distance` 0), or to the vertex nearest to `distance` mm away along the first edge's direction.
void BM_MoveSeed(benchmark::State& state, const fs::path& path, double distance) {
  Mesh m;
  if (!load(path, m, state)) return;
  ToothSegmenter seg(m);
  segment_automatically(seg);
  const int i = static_cast<int>(seg.seeds().size() / 2);
  const int v = seg.seeds()[static_cast<size_t>(i)].vertex;
  int w = seg.topology().vertex_neighbors(v)[0];
  if (distance > 0) {
    const Vec3 p = seg.mesh().positions[static_cast<size_t>(v)];
    const Vec3 target = p + distance * (seg.mesh().positions[static_cast<size_t>(w)] - p).normalized();
    double best = 1e30;
    for (int u = 0; u < seg.mesh().num_vertices(); ++u) {
      const double d = (seg.mesh().positions[static_cast<size_t>(u)] - target).squaredNorm();
      if (d < best) best = d, w = u;
    }
  }
  for (auto _ : state) {
    seg.move_seed(i, w);
    seg.move_seed(i, v);
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
  state.counters["ops_per_iter"] = 2;
}
BENCHMARK_CAPTURE(BM_MoveSeed, scan16k, kSmall, 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MoveSeed, scan200k, kLarge, 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MoveSeed, scan16k_2mm, kSmall, 2.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MoveSeed, scan200k_2mm, kLarge, 2.0)->Unit(benchmark::kMillisecond);

// The other seed corrections at 213k faces (the CLI's), one per iteration, timed; the automatic result's
// seeds are set again after each (a full run, not timed). On the middle seed's tooth (`fdi`) and the next
// seed's: a seed added 2 mm from its seed on the same tooth (incremental), that seed deleted again (a full
// run: later seeds' provisional ids shift), the two teeth merged (incremental), the tooth split in two at
// its seed and 2 mm from it (a full run).
enum class Correction { kAdd, kDelete, kMerge, kSplit };
void BM_SeedCorrection(benchmark::State& state, const fs::path& path, Correction what) {
  Mesh m;
  if (!load(path, m, state)) return;
  ToothSegmenter seg(m);
  segment_automatically(seg);
  const std::vector<ToothSeed> seeds = seg.seeds();
  const size_t i = seeds.size() / 2;
  const int v = seeds[i].vertex;
  const Vec3 p = seg.mesh().positions[static_cast<size_t>(v)];
  // The vertex of the same tooth nearest to 2 mm from the seed, towards the next seed.
  const Vec3 target =
      p + 2.0 * (seg.mesh().positions[static_cast<size_t>(seeds[i + 1].vertex)] - p).normalized();
  int w = v;
  double best = 1e30;
  for (int u = 0; u < seg.mesh().num_vertices(); ++u) {
    const double d = (seg.mesh().positions[static_cast<size_t>(u)] - target).squaredNorm();
    if (seg.labels()[static_cast<size_t>(u)] == seg.labels()[static_cast<size_t>(v)] && d < best)
      best = d, w = u;
  }
  auto setup = [&] {
    seg.set_seeds(seeds);
    if (what == Correction::kDelete) seg.add_seed(w, seeds[i].fdi);
  };
  setup();
  for (auto _ : state) {
    switch (what) {
      case Correction::kAdd:
        seg.add_seed(w, seeds[i].fdi);
        break;
      case Correction::kDelete:
        seg.delete_seed(static_cast<int>(seeds.size()));
        break;
      case Correction::kMerge:
        seg.merge_teeth(seeds[i].fdi, seeds[i + 1].fdi);
        break;
      case Correction::kSplit:
        seg.split_tooth(seeds[i].fdi, v, w);
        break;
    }
    state.PauseTiming();
    setup();
    state.ResumeTiming();
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
  state.counters["ops_per_iter"] = 1;
}
BENCHMARK_CAPTURE(BM_SeedCorrection, add / scan200k, kLarge, Correction::kAdd)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_SeedCorrection, delete / scan200k, kLarge, Correction::kDelete)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_SeedCorrection, merge / scan200k, kLarge, Correction::kMerge)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_SeedCorrection, split / scan200k, kLarge, Correction::kSplit)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
