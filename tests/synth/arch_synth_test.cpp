#include "orthoset/synth/arch_synth.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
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
