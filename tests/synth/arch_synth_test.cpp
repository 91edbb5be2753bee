#include "orthoset/synth/arch_synth.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "orthoset/synth/arch_field.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

SynthOptions small(std::uint64_t seed = 3) {
  SynthOptions o;
  o.seed = seed;
  o.target_vertices = 12000;
  return o;
}

// Number of connected vertex regions per label (over mesh edges).
std::map<int, int> regions_per_label(const Mesh& mesh, const std::vector<int>& labels) {
  const MeshTopology topo(mesh);
  std::vector<int> seen(labels.size(), 0);
  std::map<int, int> regions;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (seen[static_cast<size_t>(v)]) continue;
    const int lab = labels[static_cast<size_t>(v)];
    ++regions[lab];
    std::vector<int> stack{v};
    seen[static_cast<size_t>(v)] = 1;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (int w : topo.vertex_neighbors(u)) {
        if (!seen[static_cast<size_t>(w)] && labels[static_cast<size_t>(w)] == lab) {
          seen[static_cast<size_t>(w)] = 1;
          stack.push_back(w);
        }
      }
    }
  }
  return regions;
}

std::set<int> label_set(const std::vector<int>& labels) {
  return {labels.begin(), labels.end()};
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expect_labels_sound(const SynthArch& a) {
  ASSERT_EQ(a.labels.labels.size(), a.mesh.positions.size()) << "one label per vertex";
  for (int l : a.labels.labels) ASSERT_TRUE(is_valid_fdi(l)) << l;
  const auto regions = regions_per_label(a.mesh, a.labels.labels);
  for (const auto& [label, count] : regions) EXPECT_EQ(count, 1) << "label " << label << " is split";
  // Every placed tooth is present, and only those (plus gingiva).
  std::set<int> expected{0};
  for (const auto& t : a.layout.teeth) expected.insert(t.fdi);
  EXPECT_EQ(label_set(a.labels.labels), expected);
}

TEST(ArchSynth, ClosedUpperIsWatertightWithOneConnectedRegionPerTooth) {
  const SynthArch a = synthesize_arch(Jaw::kUpper, small());
  const ManifoldReport r = manifold_report(a.mesh);
  EXPECT_TRUE(r.is_watertight()) << r.boundary_edges << " boundary, " << r.non_manifold_edges << " nm edges, "
                                 << r.non_manifold_vertices << " nm vertices";
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.degenerate_faces, 0);
  EXPECT_EQ(a.layout.teeth.size(), 14u);
  expect_labels_sound(a);
  for (const auto& t : a.layout.teeth) EXPECT_TRUE(t.fdi / 10 == 1 || t.fdi / 10 == 2) << t.fdi;
  // The resolution control lands near its target.
  EXPECT_NEAR(a.mesh.num_vertices(), 12000, 0.1 * 12000);
}

class OpenArch : public ::testing::TestWithParam<std::tuple<Jaw, int>> {};

TEST_P(OpenArch, IsManifoldWithABoundaryAtTheBase) {
  const auto [jaw, seed] = GetParam();
  SynthOptions o = small(static_cast<std::uint64_t>(seed));
  o.closed = false;
  const SynthArch a = synthesize_arch(jaw, o);
  const MeshTopology topo(a.mesh);
  const ManifoldReport r = manifold_report(a.mesh, topo);
  EXPECT_TRUE(r.is_manifold()) << r.non_manifold_edges << " nm edges, " << r.non_manifold_vertices
                               << " nm vertices";
  EXPECT_TRUE(r.is_oriented());
  EXPECT_FALSE(r.is_closed());
  EXPECT_GE(r.boundary_loops, 1);
  EXPECT_EQ(r.components, 1);
  EXPECT_NEAR(a.mesh.num_vertices(), 12000, 0.1 * 12000);  // the removed base is not counted
  // The open boundary lies at the base, below every crown.
  double lowest_tooth = 1e9;
  for (size_t v = 0; v < a.mesh.positions.size(); ++v) {
    if (a.labels.labels[v] != 0) lowest_tooth = std::min(lowest_tooth, a.mesh.positions[v].z());
  }
  for (const auto& loop : boundary_loops(a.mesh, topo)) {
    for (int v : loop) EXPECT_LT(a.mesh.positions[static_cast<size_t>(v)].z(), lowest_tooth - 3.0);
  }
  expect_labels_sound(a);
  for (const auto& t : a.layout.teeth) EXPECT_EQ(t.fdi / 10 <= 2, jaw == Jaw::kUpper) << t.fdi;
}

INSTANTIATE_TEST_SUITE_P(JawsAndSeeds, OpenArch,
                         ::testing::Values(std::tuple(Jaw::kLower, 5), std::tuple(Jaw::kUpper, 6),
                                           std::tuple(Jaw::kLower, 4)));

TEST(ArchSynth, SameSeedGivesByteIdenticalFilesAndAnotherSeedDoesNot) {
  const auto dir = test::temp_dir("synth_determinism");
  auto write = [&](std::uint64_t seed, const std::string& name) {
    const SynthArch a = synthesize_arch(Jaw::kUpper, small(seed));
    write_mesh(a.mesh, dir / (name + ".ply"));
    write_labels(a.labels, dir / (name + ".json"));
    return std::pair{slurp(dir / (name + ".ply")),
                     slurp(dir / (name + ".json")) + tooth_poses_json({&a}, small(seed))};
  };
  const auto a = write(7, "a"), b = write(7, "b"), c = write(8, "c");
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
}

TEST(ArchSynth, MissingTeethAreAbsentAndEctopicCanineStaysLabelled) {
  SynthOptions o = small(11);
  o.teeth_per_quadrant = 8;
  o.malocclusion.missing = {15, 24};
  o.malocclusion.ectopic = {13};
  o.malocclusion.crowding = 4;
  const SynthArch a = synthesize_arch(Jaw::kUpper, o);
  const std::set<int> labels = label_set(a.labels.labels);
  EXPECT_FALSE(labels.count(15));
  EXPECT_FALSE(labels.count(24));
  EXPECT_TRUE(labels.count(13));
  EXPECT_TRUE(labels.count(18));
  EXPECT_EQ(labels.size(), 1u + 14u);  // 16 - 2 missing, plus gingiva
  EXPECT_EQ(a.layout.missing, (std::vector<int>{15, 24}));
  expect_labels_sound(a);
  // The ectopic canine stands buccal to its neighbours' line.
  const ToothPlacement* canine = nullptr;
  for (const auto& t : a.layout.teeth) {
    if (t.fdi == 13) canine = &t;
  }
  ASSERT_NE(canine, nullptr);
  EXPECT_GT(canine->applied.shift.y(), 3.0);
}

TEST(ArchSynth, FewerTeethAndRotationsAreHonoured) {
  SynthOptions o = small(2);
  o.teeth_per_quadrant = 6;
  o.malocclusion.adjust[21].rotation = 25;
  o.malocclusion.irregularity = 0;
  const SynthArch a = synthesize_arch(Jaw::kUpper, o);
  EXPECT_EQ(a.layout.teeth.size(), 12u);
  for (const auto& t : a.layout.teeth) {
    if (t.fdi == 21) {
      EXPECT_NEAR(t.applied.rotation, 25, 1e-9);
    }
    if (t.fdi == 11) {
      EXPECT_NEAR(t.applied.rotation, 0, 1e-9);
    }
    // Frames are orthonormal, occlusal axis roughly +z (crowns up in the arch frame).
    EXPECT_NEAR((t.axes.transpose() * t.axes - Eigen::Matrix3d::Identity()).norm(), 0, 1e-9);
    EXPECT_GT(t.axes(2, 2), 0.9);
  }
  expect_labels_sound(a);
}

TEST(ArchSynth, TeethLieOnTheirOwnSideWithFdiQuadrants) {
  const SynthArch up = synthesize_arch(Jaw::kUpper, small());
  for (const auto& t : up.layout.teeth) {
    // Upper arch frame: patient's left (quadrant 2) is +x.
    EXPECT_EQ(t.centre().x() > 0, t.fdi / 10 == 2) << t.fdi;
    // Labelled vertices of a tooth lie around its true centre.
  }
  std::map<int, Vec3> sum;
  std::map<int, int> count;
  for (size_t v = 0; v < up.mesh.positions.size(); ++v) {
    sum.try_emplace(up.labels.labels[v], Vec3::Zero()).first->second += up.mesh.positions[v];
    ++count[up.labels.labels[v]];
  }
  for (const auto& t : up.layout.teeth) {
    const Vec3 c = sum[t.fdi] / count[t.fdi];
    EXPECT_LT((c - t.centre()).head<2>().norm(), 2.5) << t.fdi;
  }
}

TEST(ArchSynth, PairIsInOcclusionWithoutInterpenetration) {
  SynthOptions o = small(4);
  const SynthOcclusion occ = synthesize_occlusion(o);
  EXPECT_NEAR(occ.molar_gap, 0.05, 0.05);
  EXPECT_GT(occ.overjet, 0.0);
  EXPECT_LT(occ.overjet, 8.0);
  for (const auto& t : occ.upper.layout.teeth) EXPECT_TRUE(t.fdi / 10 == 1 || t.fdi / 10 == 2);
  for (const auto& t : occ.lower.layout.teeth) EXPECT_TRUE(t.fdi / 10 == 3 || t.fdi / 10 == 4);
  expect_labels_sound(occ.upper);
  expect_labels_sound(occ.lower);
  for (const SynthArch* a : {&occ.upper, &occ.lower}) {
    const ManifoldReport r = manifold_report(a->mesh);
    EXPECT_TRUE(r.is_watertight());
    EXPECT_EQ(r.components, 1);
  }
  // Upper crowns sit above the lower ones (common frame, +z superior), and each arch keeps its side.
  double upper_teeth_z = 0, lower_teeth_z = 0;
  int nu = 0, nl = 0;
  for (size_t v = 0; v < occ.upper.mesh.positions.size(); ++v) {
    if (occ.upper.labels.labels[v]) upper_teeth_z += occ.upper.mesh.positions[v].z(), ++nu;
  }
  for (size_t v = 0; v < occ.lower.mesh.positions.size(); ++v) {
    if (occ.lower.labels.labels[v]) lower_teeth_z += occ.lower.mesh.positions[v].z(), ++nl;
  }
  EXPECT_GT(upper_teeth_z / nu, lower_teeth_z / nl + 4.0);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The gingival groove is as deep as on the real scans and labelled by their majority convention
// (docs/segmentation.md, "Synthetic arches (seg5a)"): k_min (0.5 mm fit, as the segmentation uses) of the
// labels' outline rings, T = tooth vertices next to the gum, G = gum vertices next to a tooth; on real
// scans (every 4th of the corpus, crown edges ~0.78 mm) iosseg T -0.56 / G -0.69, t3ds -0.52 / -0.80. With
// the old 1 mm crown-gum blend and labels at the deepest line the synthetic arches had T -0.61 / G -0.31.
// Measured 2026-12-15 (seg6a, the mesh split along the deepest line, 0.8 mm blend): T -0.58 / -0.52,
// G -1.36 / -1.35 (real scans: T -0.56 iosseg, -0.52 t3ds; G -0.69, -0.80). The G ring now lies on the
// deepest line itself, where real scans' G vertices scatter around it, so it is deeper than theirs.
TEST(ArchSynth, GingivalGrooveIsAsDeepAsOnRealScansAndItsDeepestLineIsGum) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true}}) {
    const SynthArch a = test::synthetic_arch(jaw, static_cast<int>(seed), closed);
    CurvatureOptions co;
    co.radius = 0.5;
    const Curvature c = principal_curvature(a.mesh, co);
    const MeshTopology topo(a.mesh);
    const auto& l = a.labels.labels;
    std::vector<double> t_ring, g_ring;
    for (int v = 0; v < a.mesh.num_vertices(); ++v) {
      const int lv = l[static_cast<size_t>(v)];
      bool across = false;
      for (int w : topo.vertex_neighbors(v))
        across = across || ((l[static_cast<size_t>(w)] == 0) != (lv == 0));
      if (across) (lv > 0 ? t_ring : g_ring).push_back(c.k_min[static_cast<size_t>(v)]);
    }
    const double t = median(t_ring), g = median(g_ring);
    RecordProperty("k_min_T_" + std::to_string(seed), std::to_string(t));
    RecordProperty("k_min_G_" + std::to_string(seed), std::to_string(g));
    EXPECT_LT(g, t) << "the deepest line of the groove is gingiva";
    EXPECT_LT(g, -0.6) << seed;
    EXPECT_GT(g, -1.6) << seed;
    EXPECT_LT(t, -0.4) << seed;
    EXPECT_GT(t, -0.7) << seed;
  }
}

// Where a labelled tooth-gum outline lies across the groove relative to the fitted concavity peak (seg8a):
// for every labelled edge (tooth vertex T, gum vertex G) whose gum end's k_min direction (0.5 mm fit) runs
// within 60 degrees of the edge, c = max(0, -k_min) is fitted by a quadric in the tangent frame (across,
// along) over the vertices within 1.2 mm (at least 10, normals within 73 degrees); the signed distance
// from the peak across the groove to the edge's midpoint, positive toward the crown, is the offset. The
// median over the edges kept, mm (NaN when none).
double outline_offset_from_concavity_peak(const Mesh& mesh, const std::vector<int>& labels) {
  CurvatureOptions co;
  co.radius = 0.5;
  const Curvature cu = principal_curvature(mesh, co);
  const std::vector<Vec3> normals = vertex_normals(mesh);
  const MeshTopology topo(mesh);
  const auto at = [](const auto& v, int i) { return v[static_cast<size_t>(i)]; };
  const double radius = 1.2;
  std::vector<double> offsets;
  std::vector<char> seen(mesh.positions.size(), 0);
  std::vector<int> stack, touched;
  for (int t = 0; t < mesh.num_vertices(); ++t) {
    if (at(labels, t) <= 0) continue;
    for (int g : topo.vertex_neighbors(t)) {
      if (at(labels, g) != 0) continue;
      const Vec3 pt = at(mesh.positions, t), pg = at(mesh.positions, g), mid = 0.5 * (pt + pg);
      const Vec3 n = (at(normals, t) + at(normals, g)).normalized();
      Vec3 across = at(cu.dir_min, g) - at(cu.dir_min, g).dot(n) * n;
      if (across.norm() < 1e-9) continue;
      across.normalize();
      if (across.dot(pt - pg) < 0) across = -across;
      if (across.dot(pt - pg) < 0.5 * (pt - pg).norm()) continue;
      const Vec3 along = n.cross(across);
      std::vector<std::array<double, 3>> samples;  // (across, along, c)
      stack.assign({t, g});
      touched = stack;
      seen[static_cast<size_t>(t)] = seen[static_cast<size_t>(g)] = 1;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        const Vec3 q = at(mesh.positions, v) - mid;
        samples.push_back({q.dot(across), q.dot(along), std::max(0.0, -at(cu.k_min, v))});
        for (int u : topo.vertex_neighbors(v))
          if (!seen[static_cast<size_t>(u)] && (at(mesh.positions, u) - mid).norm() < radius &&
              at(normals, u).dot(n) > 0.3) {
            seen[static_cast<size_t>(u)] = 1;
            touched.push_back(u);
            stack.push_back(u);
          }
      }
      for (int v : touched) seen[static_cast<size_t>(v)] = 0;
      if (samples.size() < 10) continue;
      Eigen::MatrixXd a(static_cast<Eigen::Index>(samples.size()), 6);
      Eigen::VectorXd b(static_cast<Eigen::Index>(samples.size()));
      for (size_t i = 0; i < samples.size(); ++i) {
        const double x = samples[i][0], y = samples[i][1];
        a.row(static_cast<Eigen::Index>(i)) << 1, x, x * x, y, y * y, x * y;
        b(static_cast<Eigen::Index>(i)) = samples[i][2];
      }
      const Eigen::VectorXd f = a.colPivHouseholderQr().solve(b);
      if (!(f(2) < 0)) continue;  // no maximum across the groove
      const double peak = -f(1) / (2 * f(2));
      if (std::abs(peak) < radius) offsets.push_back(-peak);
    }
  }
  return offsets.empty() ? std::nan("") : median(offsets);
}

// The synthetic labels follow the real annotators' convention across the groove: their outline lies on the
// crown side of the fitted concavity peak by about as much as the real labels' (seg8a, measured 2026-12-15
// on every 4th scan from the 1st and from the 3rd, medians of the scans' medians: iosseg 0.051 mm (59
// scans), t3ds 0.056 (14), alsh 0.018 (6); synthetic 20k 0.061 / 0.065, 100k 0.010 / 0.017). Here the 20k
// arches, and up to 8 real scans (iosseg and t3ds) when ../shared/data is there.
TEST(ArchSynth, LabelOutlineLiesAcrossTheGrooveWhereTheRealLabelsPutIt) {
  std::vector<double> synthetic;
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true}}) {
    const SynthArch a = test::synthetic_arch(jaw, static_cast<int>(seed), closed);
    const double off = outline_offset_from_concavity_peak(a.mesh, a.labels.labels);
    RecordProperty("offset_mm_" + std::to_string(seed), std::to_string(off));
    EXPECT_GT(off, 0.0) << "the outline lies on the crown's side of the peak";
    EXPECT_LT(off, 0.12) << "within a fifth of an edge of the peak";
    synthetic.push_back(off);
  }
  if (test::scans_dir().empty()) return;
  std::vector<std::filesystem::path> scans;
  for (const auto& entry : std::filesystem::directory_iterator(test::scans_dir()))
    if (entry.path().extension() == ".ply" && entry.path().filename().string().rfind("alsh", 0) != 0)
      scans.push_back(entry.path());
  std::sort(scans.begin(), scans.end());
  std::vector<double> real;
  for (size_t i = 0; i < scans.size() && real.size() < 8; i += 18) {  // a spread-out handful
    const WeldedMesh w = weld_duplicate_vertices(read_mesh(scans[i]));
    const ToothLabels gt = read_labels(std::filesystem::path(scans[i]).replace_extension(".json"));
    std::vector<int> labels(w.mesh.positions.size(), 0);
    for (size_t k = 0; k < gt.labels.size(); ++k) labels[static_cast<size_t>(w.to_welded[k])] = gt.labels[k];
    real.push_back(outline_offset_from_concavity_peak(w.mesh, labels));
  }
  if (real.empty()) return;
  const double r = median(real);
  RecordProperty("offset_mm_real", std::to_string(r));
  RecordProperty("real_scans", std::to_string(real.size()));
  EXPECT_GT(r, 0.0);
  for (double s : synthetic) EXPECT_NEAR(s, r, 0.04) << "synthetic against " << real.size() << " real scans";
}

// The labels are exact at mesh resolution: the gum vertices next to a crown lie on the groove's deepest
// line (crown field = gum field, within 0.01 mm), and two crowns' vertices that share an edge lie clearly
// on either side of their contact line (crown fields differ). The mesh stays as requested. Measured
// (seg6a): on the line 869 of 870 (seed 1) and 723 of 723 (seed 2); contact edges with both ends at least
// 0.1 of the edge off the line 320 of 338 and 340 of 387 (a move that would turn a face over is skipped).
TEST(ArchSynth, LabelBoundaryIsAVertexLineOnTheDeepestLine) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true}}) {
    const SynthArch a = test::synthetic_arch(jaw, static_cast<int>(seed), closed);
    ArchFieldOptions fo;
    fo.base_depth = closed ? 10 : 7;
    fo.seed = static_cast<std::uint64_t>(seed);
    const ArchField field(a.layout, fo);
    const MeshTopology topo(a.mesh);
    const auto& l = a.labels.labels;
    int ring = 0, on_line = 0, contacts = 0, clear = 0;
    for (int v = 0; v < a.mesh.num_vertices(); ++v) {
      const int lv = l[static_cast<size_t>(v)];
      for (int w : topo.vertex_neighbors(v)) {
        const int lw = l[static_cast<size_t>(w)];
        if (lv == 0 && lw > 0) {
          const ArchField::Parts p = field.parts(a.mesh.positions[static_cast<size_t>(v)]);
          ++ring;
          on_line += std::abs(p.gum_distance - p.tooth_distance) < 0.01 ? 1 : 0;
          break;
        }
        if (lv > 0 && lw > 0 && lv != lw && v < w) {
          auto index = [&](int fdi) {
            for (size_t i = 0; i < a.layout.teeth.size(); ++i)
              if (a.layout.teeth[i].fdi == fdi) return static_cast<int>(i);
            return -1;
          };
          const Vec3& x = a.mesh.positions[static_cast<size_t>(v)];
          const Vec3& y = a.mesh.positions[static_cast<size_t>(w)];
          const double dv = field.crown(x, index(lv)) - field.crown(x, index(lw));
          const double dw = field.crown(y, index(lv)) - field.crown(y, index(lw));
          ++contacts;
          clear += dv < 0 && dw > 0 && -dv / (dw - dv) > 0.1 && dw / (dw - dv) > 0.1 ? 1 : 0;
        }
      }
    }
    EXPECT_GT(ring, 500) << seed;
    EXPECT_GT(on_line, 0.98 * ring) << seed << ": " << on_line << " of " << ring;
    EXPECT_GT(contacts, 100) << seed;
    EXPECT_GT(clear, 0.8 * contacts) << seed << ": " << clear << " of " << contacts;
    EXPECT_NEAR(a.mesh.num_vertices(), 20000, 1500) << seed;
  }
}

TEST(ArchSynth, RejectsBadOptionsWithAMessage) {
  SynthOptions o = small();
  o.malocclusion.missing = {19};
  EXPECT_THROW(synthesize_arch(Jaw::kUpper, o), InvalidInput);
  o = small();
  o.malocclusion.ectopic = {14};
  try {
    synthesize_arch(Jaw::kUpper, o);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("not a canine"), std::string::npos) << e.what();
  }
  o = small();
  o.malocclusion.missing = {36};  // a lower tooth for an upper arch
  EXPECT_THROW(synthesize_arch(Jaw::kUpper, o), InvalidInput);
  o = small();
  o.target_vertices = 10;
  EXPECT_THROW(synthesize_arch(Jaw::kUpper, o), InvalidInput);
}

}  // namespace
}  // namespace orthoset
