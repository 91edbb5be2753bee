// A fixed sequence of incremental corrections (paint strokes, undo / redo, seed moves), printed as one
// line per step with a hash of the labels and of the feature boundary: a speed-only change to the
// incremental paths must print the same lines as the build before it (`diff` the two outputs).
//
//   build/release/bench/segmentation_replay [SCAN.ply ...] > replay.txt
//
// Without arguments: the benchmarks' 213k-face scan (automatic mode) and three 16k-face scans, each in
// automatic mode and seeded mode (one seed per labelled tooth at its crown's centre, as eval-segmentation).
// Not a test (it asserts nothing): the reference is the output of the build it is compared with.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/welding.hpp"

namespace {

namespace fs = std::filesystem;
using namespace orthoset;

template <class T>
uint64_t fnv(const std::vector<T>& values) {
  uint64_t h = 1469598103934665603ull;
  for (const T& x : values) {
    const auto u = static_cast<uint64_t>(static_cast<int64_t>(x));
    for (int b = 0; b < 8; ++b) h = (h ^ ((u >> (8 * b)) & 0xff)) * 1099511628211ull;
  }
  return h;
}

int step = 0;
void print(const ToothSegmenter& seg, const std::string& what) {
  int teeth = 0;
  for (int l : seg.labels()) teeth += l > 0 ? 1 : 0;
  std::printf("%4d %-28s labels %016llx boundary %016llx tooth-vertices %d\n", step++, what.c_str(),
              static_cast<unsigned long long>(fnv(seg.labels())),
              static_cast<unsigned long long>(fnv(seg.boundary())), teeth);
  std::fflush(stdout);
}

// The outline vertex of seed i's tooth nearest to its seed (as the PaintStroke benchmark).
int outline_near_seed(const ToothSegmenter& seg, size_t i) {
  const ToothSeed seed = seg.seeds()[i];
  const auto& L = seg.labels();
  const Vec3 at = seg.mesh().positions[static_cast<size_t>(seed.vertex)];
  int v = seed.vertex;
  double best = 1e30;
  for (int u = 0; u < seg.mesh().num_vertices(); ++u) {
    if (L[static_cast<size_t>(u)] != L[static_cast<size_t>(seed.vertex)]) continue;
    bool outline = false;
    for (int w : seg.topology().vertex_neighbors(u))
      outline = outline || L[static_cast<size_t>(w)] != L[static_cast<size_t>(u)];
    const double d = (seg.mesh().positions[static_cast<size_t>(u)] - at).squaredNorm();
    if (outline && d < best) best = d, v = u;
  }
  return v;
}

int nearest_vertex(const ToothSegmenter& seg, const Vec3& p) {
  int w = 0;
  double best = 1e30;
  for (int u = 0; u < seg.mesh().num_vertices(); ++u) {
    const double d = (seg.mesh().positions[static_cast<size_t>(u)] - p).squaredNorm();
    if (d < best) best = d, w = u;
  }
  return w;
}

void replay(ToothSegmenter& seg, const std::string& name) {
  print(seg, name + " start");
  const size_t n = seg.seeds().size();
  for (size_t i = 0; i < n; i += 3) {
    const std::string t = "seed" + std::to_string(i) + " ";
    const int v = outline_near_seed(seg, i);
    const Vec3 p = seg.mesh().positions[static_cast<size_t>(v)];
    seg.paint({p, 2.0, PaintMode::kAdd});
    print(seg, t + "add 2mm");
    seg.undo_paint();
    print(seg, t + "undo");
    seg.paint({p, 2.0, PaintMode::kErase});
    print(seg, t + "erase 2mm");
    seg.paint({p, 0.8, PaintMode::kAdd});
    print(seg, t + "add 0.8mm");
    seg.undo_paint();
    print(seg, t + "undo");
    seg.redo_paint();
    print(seg, t + "redo");
    const int s = seg.seeds()[i].vertex;
    const int nb = seg.topology().vertex_neighbors(s)[0];
    seg.move_seed(static_cast<int>(i), nb);
    print(seg, t + "move to neighbour");
    const Vec3 ps = seg.mesh().positions[static_cast<size_t>(s)];
    const Vec3 dir = (seg.mesh().positions[static_cast<size_t>(nb)] - ps).normalized();
    seg.move_seed(static_cast<int>(i), nearest_vertex(seg, ps + 2.0 * dir));
    print(seg, t + "move 2mm");
    seg.move_seed(static_cast<int>(i), s);
    print(seg, t + "move back");
    seg.undo_paint();
    print(seg, t + "undo after seeds");
    seg.undo_paint();
    print(seg, t + "undo after seeds");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path shared = ORTHOSET_SHARED_DIR;
  std::vector<fs::path> scans;
  for (int a = 1; a < argc; ++a) scans.emplace_back(argv[a]);
  if (scans.empty()) {
    scans.push_back(shared / "data" / "unlabeled" / "osstem-temp-unknown.ply");
    for (const char* s : {"iosseg-065-lower", "iosseg-072-lower", "t3ds-013H18FF-upper"})
      scans.push_back(shared / "data" / "scans" / (std::string(s) + ".ply"));
  }
  for (const fs::path& scan : scans) {
    const Mesh raw = read_mesh(scan);
    const WeldedMesh welded = weld_duplicate_vertices(raw);
    {
      ToothSegmenter seg(welded.mesh);
      segment_automatically(seg);
      replay(seg, scan.stem().string() + " automatic");
    }
    fs::path json = scan;
    json.replace_extension(".json");
    if (!fs::exists(json)) continue;
    const ToothLabels gt = read_labels(json);
    std::vector<ToothSeed> seeds;
    for (const auto& s : central_vertices(raw, MeshTopology(raw), gt.labels))
      seeds.push_back({welded.to_welded[static_cast<size_t>(s.vertex)], s.label});
    ToothSegmenter seg(welded.mesh, with_centred_seeds({}));
    seg.set_seeds(seeds);
    replay(seg, scan.stem().string() + " seeded");
  }
  return 0;
}
