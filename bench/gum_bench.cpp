// Gum morph speed (issue 6): precompute and per-update time of each method on a ~150k-vertex gum.
//
// The labelled real scans are decimated to ~8k vertices and the full-resolution scan has no labels, so
// the benchmark case is a labelled real scan (t3ds-013H18FF-upper from ../shared/data/scans) split
// 1-to-n² (every triangle into n² with its label, positions on the original flat triangles): n = 7 gives
// ~390k vertices of which ~187k are free gum vertices (the count is printed as a counter).
// Update = every tooth moved (1 mm and 5° each), all arch vertices written (teeth rigid, gum blended).
// Method 3 is the RBF in gum4's flip-free set-up (papillae widened by 3.5 mm, border following within 6 mm),
// method 4 the default set-up (papillae widened by 3.5 mm, blend anchors, border fixed; the precompute
// includes placing the blend anchors).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "orthoset/gum/blend_anchors.hpp"
#include "orthoset/gum/border_feasibility.hpp"
#include "orthoset/gum/fold_relax.hpp"
#include "orthoset/gum/gum_deformer.hpp"
#include "orthoset/gum/harmonic_morph.hpp"
#include "orthoset/gum/morph_quality.hpp"
#include "orthoset/gum/papilla.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/teeth/poses.hpp"
#include "orthoset/teeth/tooth_frame.hpp"

namespace {

using namespace orthoset;

// Splits every face into n² faces (shared edge points, so the result stays manifold); labels follow.
void subdivide(const Mesh& in, const std::vector<int>& labels_in, int n, Mesh& out,
               std::vector<int>& labels) {
  out = Mesh{};
  labels.clear();
  out.positions = in.positions;
  std::map<std::tuple<int, int, int>, int> edge_points;  // (lo, hi, steps from lo) -> vertex
  auto point = [&](int a, int b, int i) -> int {         // i steps from a toward b, 0 < i < n
    const bool swap = a > b;
    const int lo = swap ? b : a, hi = swap ? a : b, s = swap ? n - i : i;
    auto [it, inserted] = edge_points.try_emplace({lo, hi, s}, out.num_vertices());
    if (inserted) {
      const double t = static_cast<double>(s) / n;
      out.positions.push_back((1 - t) * in.positions[static_cast<size_t>(lo)] +
                              t * in.positions[static_cast<size_t>(hi)]);
    }
    return it->second;
  };
  for (size_t f = 0; f < in.faces.size(); ++f) {
    const auto [a, b, c] = in.faces[f];
    // grid[i][j]: point i*(B-A)/n + j*(C-A)/n + A, i + j <= n.
    std::vector<std::vector<int>> grid(static_cast<size_t>(n) + 1);
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        int v;
        if (i == 0 && j == 0)
          v = a;
        else if (i == n)
          v = b;
        else if (j == n)
          v = c;
        else if (j == 0)
          v = point(a, b, i);
        else if (i == 0)
          v = point(a, c, j);
        else if (i + j == n)
          v = point(b, c, j);
        else {
          v = out.num_vertices();
          const Vec3& pa = in.positions[static_cast<size_t>(a)];
          out.positions.push_back(pa +
                                  (in.positions[static_cast<size_t>(b)] - pa) * (static_cast<double>(i) / n) +
                                  (in.positions[static_cast<size_t>(c)] - pa) * (static_cast<double>(j) / n));
        }
        grid[static_cast<size_t>(i)].push_back(v);
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        const auto g = [&](int x, int y) { return grid[static_cast<size_t>(x)][static_cast<size_t>(y)]; };
        out.faces.push_back({g(i, j), g(i + 1, j), g(i, j + 1)});
        labels.push_back(labels_in[f]);
        if (i + j + 1 < n) {
          out.faces.push_back({g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)});
          labels.push_back(labels_in[f]);
        }
      }
    }
  }
}

struct Case {
  Mesh arch;
  ArchParts parts;
  ArchParts wide_parts;  // papillae widened by 3.5 mm (on the scan, then split): methods 3 and 4
  ArchFrames frames;
  std::vector<Eigen::Isometry3d> motions;
};

std::unique_ptr<Case> make_case(const char* id, int split = 7) {
  const std::filesystem::path dir = std::filesystem::path(ORTHOSET_SHARED_DIR) / "data" / "scans";
  if (!std::filesystem::exists(dir / (std::string(id) + ".ply"))) return std::unique_ptr<Case>();
  const Mesh coarse = read_mesh(dir / (std::string(id) + ".ply"));
  const ToothLabels labels = read_labels(dir / (std::string(id) + ".json"));
  const ArchParts coarse_parts = extract_parts(coarse, labels.labels);
  auto out = std::make_unique<Case>();
  std::vector<int> fine_labels;
  subdivide(coarse, coarse_parts.face_label, split, out->arch, fine_labels);
  out->parts = extract_parts_from_face_labels(out->arch, fine_labels);
  std::vector<int> wide_labels;
  Mesh unused;
  subdivide(coarse, widen_papillae(coarse, coarse_parts, 3.5).face_label, split, unused, wide_labels);
  out->wide_parts = extract_parts_from_face_labels(out->arch, wide_labels);
  out->frames = tooth_frames(out->arch, out->parts);
  for (const auto& fr : out->frames.teeth) {
    ToothMotion m;
    m.translation = 1.0 * fr.buccal;
    m.axis = fr.mesial;
    m.angle_deg = 5.0;
    out->motions.push_back(m.to_isometry(fr.origin));
  }
  return out;
}

// The bench's arch: t3ds-013H18FF-upper split 1-to-49 (its scan border, a small hole, lies far from the
// teeth).
const Case* bench_case() {
  static std::unique_ptr<Case> c = make_case("t3ds-013H18FF-upper");
  return c.get();
}
// A close-cut intra-oral scan split the same way: iosseg-048-lower (cut 1-2 mm behind 37 and 47).
const Case* close_cut_case() {
  static std::unique_ptr<Case> c = make_case("iosseg-048-lower");
  return c.get();
}

// Method 3: the RBF in gum4's flip-free set-up (3.5 mm papillae, border following within 6 mm); method 4: the
// default set-up (3.5 mm papillae with blend anchors, border fixed).
const ArchParts& parts_of(const Case& c, int method) {
  return method >= 3 ? c.wide_parts : c.parts;
}

GumWeights weights(const Case& c, int method) {
  if (method == 0) return rbf_gum_weights(c.arch, c.parts);
  if (method == 3) {
    RbfMorphOptions o;
    o.border_follow_distance = 6.0;
    return rbf_gum_weights(c.arch, c.wide_parts, o);
  }
  if (method == 4) {
    RbfMorphOptions o;
    o.blend_anchors = gum_blend_anchors(c.arch, c.parts, c.wide_parts);
    return rbf_gum_weights(c.arch, c.wide_parts, o);
  }
  HarmonicMorphOptions o;
  o.order = method;  // 1 harmonic, 2 biharmonic
  return harmonic_gum_weights(c.arch, c.parts, o);
}
const char* kNames[] = {"rbf_wendland_c2", "harmonic", "biharmonic", "rbf_flip_free", "rbf_default"};

void BM_Precompute(benchmark::State& state) {
  const Case* c = bench_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  const int method = static_cast<int>(state.range(0));
  state.SetLabel(kNames[method]);
  size_t entries = 0;
  for (auto _ : state) {
    const GumWeights w = weights(*c, method);
    entries = w.num_entries();
    benchmark::DoNotOptimize(entries);
  }
  state.counters["arch_vertices"] = static_cast<double>(c->arch.num_vertices());
  state.counters["weight_entries"] = static_cast<double>(entries);
}
BENCHMARK(BM_Precompute)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

void BM_Update(benchmark::State& state) {
  const Case* c = bench_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  const int method = static_cast<int>(state.range(0));
  state.SetLabel(kNames[method]);
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                    static_cast<size_t>(state.range(1)));
  static std::map<int, std::unique_ptr<GumMorph>> morphs;
  auto& morph = morphs[method];
  if (!morph) morph = std::make_unique<GumMorph>(c->arch, parts_of(*c, method), weights(*c, method));
  std::vector<Vec3> out(c->arch.positions.size());
  for (auto _ : state) {
    morph->apply(c->motions, out);
    benchmark::ClobberMemory();
  }
  state.counters["free_gum_vertices"] = static_cast<double>(morph->num_free_gum_vertices());
  state.counters["arch_vertices"] = static_cast<double>(c->arch.num_vertices());
  state.counters["threads"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_Update)->ArgsProduct({{0, 1, 2, 3, 4}, {1, 2}})->Unit(benchmark::kMillisecond);

// The default set-up's update as `orthoset deform` runs it (GumDeformer): the morph, the BorderFeasibility
// check, the border release of a tooth whose move the fixed border cannot take, then the FoldRelaxer's check
// of the watched faces (and a relaxation where one folded). First argument: 0 the bench arch with its motions
// (every tooth 1 mm buccal + 5° torque); 1 the close-cut arch, same motions; 2 the close-cut arch, every
// tooth 3 mm intrusion + 20° tip (infeasible by the border: released). Second: threads (the morph and the
// relaxer's count; the rest is serial). Third: 1 the whole update, 0 the morph alone (baseline).
void BM_UpdateRelaxed(benchmark::State& state) {
  const int scenario = static_cast<int>(state.range(0));
  const Case* c = scenario == 0 || scenario == 3 ? bench_case() : close_cut_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                    static_cast<size_t>(state.range(1)));
  static std::map<std::pair<const Case*, int64_t>, std::unique_ptr<GumDeformer>> prepared;
  auto& p = prepared[{c, state.range(3)}];
  if (!p) {
    GumDeformerOptions o;
    // 0: every face with the near-border safety; 1: the default; 2: gum6's (faces away from a border
    // unwatched)
    if (state.range(3) == 0) o.relax.watch_distance = 0.0;
    if (state.range(3) == 2) o.relax.far_watch_safety = 0.0;
    p = std::make_unique<GumDeformer>(c->arch, c->wide_parts, weights(*c, 4), o);
  }
  std::vector<Eigen::Isometry3d> motions = c->motions;
  if (scenario == 3) {  // one tooth moved
    for (size_t t = 0; t < motions.size(); ++t)
      if (t != 3) motions[t] = Eigen::Isometry3d::Identity();
  }
  if (scenario == 2) {
    const ArchFrames frames = tooth_frames(c->arch, c->wide_parts);
    for (size_t t = 0; t < motions.size(); ++t) {
      ToothMotion m;
      m.translation = -3.0 * frames.teeth[t].occlusal;
      m.axis = frames.teeth[t].buccal;
      m.angle_deg = 20.0;
      motions[t] = m.to_isometry(frames.teeth[t].origin);
    }
  }
  const bool whole = state.range(2) != 0;
  std::vector<Vec3> out(c->arch.positions.size());
  GumUpdateResult r;
  for (auto _ : state) {
    if (whole) {
      r = p->update(motions, out);
    } else {
      p->morph().apply(motions, out);
    }
    benchmark::ClobberMemory();
  }
  state.counters["arch_vertices"] = static_cast<double>(c->arch.num_vertices());
  state.counters["free_gum_vertices"] = static_cast<double>(p->morph().num_free_gum_vertices());
  state.counters["watched_faces"] = static_cast<double>(p->relaxer().num_watched_faces());
  state.counters["release_entries"] = static_cast<double>(p->morph().weights().release_vertex.size());
  state.counters["released_teeth"] = static_cast<double>(r.released.size());
  state.counters["flipped_before"] = r.relax.flipped_before;
  state.counters["flipped_after"] = r.relax.flipped_after;
  state.counters["crossings_left"] = r.relax.crossings_after + r.crossings_left;
  state.counters["crossings_unchecked"] = r.crossings_unchecked;
  state.counters["checked_faces"] = r.relax.checked_faces;
  state.counters["border_pairs"] = static_cast<double>(p->feasibility().num_pairs());
  state.counters["worst_pass"] = r.fixed_border.worst.pass;
  state.counters["threads"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_UpdateRelaxed)
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}, {0, 1}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

// The precompute that the GumDeformer (BorderFeasibility, FoldRelaxer) adds to the default set-up's weights.
void BM_RelaxerAndFeasibilitySetup(benchmark::State& state) {
  const Case* c = state.range(0) == 0 ? bench_case() : close_cut_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  const GumWeights w = weights(*c, 4);
  for (auto _ : state) {
    const FoldRelaxer relaxer(c->arch, c->wide_parts, w);
    const BorderFeasibility feasibility(c->arch, c->wide_parts, w);
    benchmark::DoNotOptimize(relaxer.num_watched_faces() + feasibility.num_pairs());
  }
}
BENCHMARK(BM_RelaxerAndFeasibilitySetup)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3);

// The default set-up's whole precompute as `orthoset deform` runs it, once per segmentation: the blend
// anchors, the RBF weights (with each tooth's border release) and the GumDeformer (BorderFeasibility,
// FoldRelaxer). First argument: 0 the bench arch, 1 the close-cut arch; second: 0 as in gum6 (every step
// computing the scan border's flags itself, no border release), 1 the flags computed once and passed to every
// step, 2 that and the border release (the default since gum7). CPU = the whole process's (every thread).
void BM_DefaultSetup(benchmark::State& state) {
  const Case* c = state.range(0) == 0 ? bench_case() : close_cut_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  const bool shared = state.range(1) >= 1;
  size_t entries = 0, release = 0;
  for (auto _ : state) {
    const std::vector<char> flags = shared ? scan_border_flags(c->arch) : std::vector<char>{};
    BlendAnchorOptions bo;
    bo.border_flags = flags;
    RbfMorphOptions o;
    o.blend_anchors = gum_blend_anchors(c->arch, c->parts, c->wide_parts, bo);
    o.border_flags = flags;
    if (state.range(1) < 2) o.border_release_distance = 0.0;
    GumDeformerOptions go;
    go.border_flags = flags;
    const GumDeformer d(c->arch, c->wide_parts, rbf_gum_weights(c->arch, c->wide_parts, o), go);
    entries = d.morph().weights().num_entries();
    release = d.morph().weights().release_vertex.size();
    benchmark::DoNotOptimize(entries);
  }
  state.counters["weight_entries"] = static_cast<double>(entries);
  state.counters["release_entries"] = static_cast<double>(release);
}
BENCHMARK(BM_DefaultSetup)
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The issue's speed goal as stated: "update of a 150k-vertex gum for all teeth moved in under 5 ms on 2
// cores; precompute in under 1 s; both methods side by side". The goal's arch: t3ds-013H18FF-upper split
// 1-to-25 (n = 5: ~200k vertices, ~144k free gum vertices in the default set-up; the 1-to-49 bench arch
// above, 283k free gum, is the stress case). Both methods as `orthoset deform` runs them on the widened cut
// (papillae 3.5 mm): 0 the default (RBF with blend anchors and the border release), 1 harmonic, 2 biharmonic
// (`--method harmonic|biharmonic`: the same GumDeformer without a release).
const Case* goal_case() {
  static std::unique_ptr<Case> c = make_case("t3ds-013H18FF-upper", 5);
  return c.get();
}
const char* kDeformNames[] = {"rbf_default", "harmonic", "biharmonic"};

// The whole set-up as `orthoset deform` runs it once per segmentation: the scan border's flags, then (RBF)
// the blend anchors and the weights with each tooth's border release, or (harmonic, biharmonic) the weights,
// then the GumDeformer (BorderFeasibility, FoldRelaxer). Argument: the method. CPU = the whole process's.
std::unique_ptr<GumDeformer> deform_setup(const Case& c, int method) {
  const std::vector<char> flags = scan_border_flags(c.arch);
  GumWeights w;
  if (method == 0) {
    BlendAnchorOptions bo;
    bo.border_flags = flags;
    RbfMorphOptions o;
    o.blend_anchors = gum_blend_anchors(c.arch, c.parts, c.wide_parts, bo);
    o.border_flags = flags;
    w = rbf_gum_weights(c.arch, c.wide_parts, o);
  } else {
    HarmonicMorphOptions o;
    o.order = method;
    w = harmonic_gum_weights(c.arch, c.wide_parts, o);
  }
  GumDeformerOptions go;
  go.border_flags = flags;
  return std::make_unique<GumDeformer>(c.arch, c.wide_parts, std::move(w), go);
}
void BM_GoalSetup(benchmark::State& state) {
  const Case* c = goal_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  const int method = static_cast<int>(state.range(0));
  state.SetLabel(kDeformNames[method]);
  size_t entries = 0, free_gum = 0;
  for (auto _ : state) {
    const std::unique_ptr<GumDeformer> d = deform_setup(*c, method);
    entries = d->morph().weights().num_entries();
    free_gum = static_cast<size_t>(d->morph().num_free_gum_vertices());
    benchmark::DoNotOptimize(entries);
  }
  state.counters["arch_vertices"] = static_cast<double>(c->arch.num_vertices());
  state.counters["free_gum_vertices"] = static_cast<double>(free_gum);
  state.counters["weight_entries"] = static_cast<double>(entries);
}
BENCHMARK(BM_GoalSetup)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// One update as `orthoset deform` runs it (GumDeformer::update: the morph, the border check, a release where
// needed, the fold relaxer's watch), every tooth moved 1 mm buccal + 5° torque. Arguments: the method (as
// BM_GoalSetup), threads, and 1 the whole update / 0 the morph alone. Counters: the flips and the worst and
// 99th-percentile dihedral change of that update (morph_quality, outside the timed loop).
void BM_GoalUpdate(benchmark::State& state) {
  const Case* c = goal_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  const int method = static_cast<int>(state.range(0));
  state.SetLabel(kDeformNames[method]);
  static std::map<int, std::unique_ptr<GumDeformer>> prepared;
  auto& d = prepared[method];
  if (!d) d = deform_setup(*c, method);
  const tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                    static_cast<size_t>(state.range(1)));
  const bool whole = state.range(2) != 0;
  std::vector<Vec3> out(c->arch.positions.size());
  GumUpdateResult r;
  for (auto _ : state) {
    if (whole) {
      r = d->update(c->motions, out);
    } else {
      d->morph().apply(c->motions, out);
    }
    benchmark::ClobberMemory();
  }
  const MorphQuality q = morph_quality(c->arch, c->wide_parts, out);
  state.counters["free_gum_vertices"] = static_cast<double>(d->morph().num_free_gum_vertices());
  state.counters["gum_vertices"] = static_cast<double>(
      std::count(c->wide_parts.vertex_tooth.begin(), c->wide_parts.vertex_tooth.end(), -1));
  state.counters["checked_faces"] = r.relax.checked_faces;
  state.counters["flips"] = q.flipped_faces;
  state.counters["worst_dihedral_deg"] = q.max_dihedral_change_deg;
  state.counters["p99_dihedral_deg"] = q.p99_dihedral_change_deg;
  state.counters["threads"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_GoalUpdate)->ArgsProduct({{0, 1, 2}, {1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_Extraction(benchmark::State& state) {
  const Case* c = bench_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  for (auto _ : state) {
    const ArchParts p = extract_parts_from_face_labels(c->arch, c->parts.face_label);
    benchmark::DoNotOptimize(p.teeth.size());
  }
}
BENCHMARK(BM_Extraction)->Unit(benchmark::kMillisecond)->Iterations(1);

// Placing the blend anchors of the default set-up on the split arch (part of method 4's precompute).
void BM_BlendAnchors(benchmark::State& state) {
  const Case* c = bench_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  size_t n = 0;
  for (auto _ : state) {
    n = gum_blend_anchors(c->arch, c->parts, c->wide_parts).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["candidates"] = static_cast<double>(n);
}
BENCHMARK(BM_BlendAnchors)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

// Widening the papillae of the split arch (once per segmentation, before the precompute); argument: the width
// in tenths of a mm (20: the default, 35: the flip-free set-up).
void BM_Widening(benchmark::State& state) {
  const Case* c = bench_case();
  if (!c) return state.SkipWithError("../shared/data absent");
  const double width = static_cast<double>(state.range(0)) / 10.0;
  for (auto _ : state) {
    const ArchParts p = widen_papillae(c->arch, c->parts, width);
    benchmark::DoNotOptimize(p.teeth.size());
  }
}
BENCHMARK(BM_Widening)->Arg(20)->Arg(35)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
