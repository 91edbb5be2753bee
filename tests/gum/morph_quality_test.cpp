// The quality properties for every morph method, on the synthetic arch and on real scans.
#include "orthoset/gum/morph_quality.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <span>
#include <string_view>

#include "gum/morph_properties.hpp"
#include "orthoset/collision/overlap.hpp"
#include "orthoset/collision/time_of_contact.hpp"
#include "orthoset/gum/blend_anchors.hpp"
#include "orthoset/gum/border_feasibility.hpp"
#include "orthoset/gum/fold_relax.hpp"
#include "orthoset/gum/gum_deformer.hpp"
#include "orthoset/gum/harmonic_morph.hpp"
#include "orthoset/gum/papilla.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/gum/untangle.hpp"
#include "orthoset/mesh/topology.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

struct Method {
  const char* name;
  GumWeights (*build)(const Mesh&, const ArchParts&);
};
const Method kMethods[] = {
    {"rbf", [](const Mesh& m, const ArchParts& p) { return rbf_gum_weights(m, p); }},
    {"harmonic",
     [](const Mesh& m, const ArchParts& p) {
       HarmonicMorphOptions o;
       o.order = 1;
       return harmonic_gum_weights(m, p, o);
     }},
    {"biharmonic", [](const Mesh& m, const ArchParts& p) { return harmonic_gum_weights(m, p); }},
};

TEST(MorphQuality, IdentityIsPerfect) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const MorphQuality q = morph_quality(a.mesh, parts, a.mesh.positions);
  EXPECT_EQ(q.flipped_faces, 0);
  EXPECT_EQ(q.max_dihedral_change_deg, 0.0);
  EXPECT_EQ(q.max_stretch, 1.0);
  EXPECT_GT(q.gum_faces, 0);
}

TEST(MorphQuality, DetectsAFlippedFace) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  std::vector<Vec3> moved = a.mesh.positions;
  // Push a far gum vertex (grid corner region) through its neighbours.
  size_t v = 0;
  for (size_t i = 0; i < moved.size(); ++i) {
    if ((moved[i].head<2>() - Eigen::Vector2d(0, -20)).norm() < 0.2) v = i;
  }
  moved[v].x() += 2.0;
  const MorphQuality q = morph_quality(a.mesh, parts, moved);
  EXPECT_GT(q.flipped_faces, 0);
  EXPECT_GT(q.max_stretch, 2.0);
}

// Single-tooth clinical moves of every tooth and whole-arch combinations (all teeth the same move, every
// second tooth, neighbours alternating: up to 6 mm / 40° between neighbours) on the synthetic arch (2.4 mm
// papillae): no flip, no collapsed face, no gum self-intersection, seam closed, dihedral change bounded
// (99th percentile < 20°, worst edge < 100° for the RBF, 120° for the harmonic morph: the margin crease
// itself turns with a 20° tip). The RBF morph (the default) passes every scenario; the harmonic morph every
// single-tooth move (it flips 1-7 faces in three alternating combinations); the biharmonic morph overshoots
// (no maximum principle) and flips 2-70 faces in 5 of the 81 scenarios (docs/gum.md), so it is not asserted
// here.
// The default set-up (`orthoset deform`: papillae widened by 3.5 mm, blend anchors) passes every scenario too
// (measured over the single-tooth moves: p99 8.5°, worst 67.8°).
TEST(MorphQuality, SyntheticArchClinicalMovesKeepTheGumValid) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts cut = extract_parts(a.mesh, a.labels);
  const ArchParts widened = widen_papillae(a.mesh, cut, 3.5);
  const Method default_setup{"rbf, default set-up", [](const Mesh& m, const ArchParts& p) {
                               RbfMorphOptions o;
                               o.blend_anchors =
                                   gum_blend_anchors(m, extract_parts(m, test::synthetic_arch().labels), p);
                               return rbf_gum_weights(m, p, o);
                             }};
  for (const Method& method : {kMethods[0], kMethods[1], default_setup}) {
    SCOPED_TRACE(method.name);
    const bool rbf = std::string(method.name).rfind("rbf", 0) == 0;
    const ArchParts& parts = method.name == default_setup.name ? widened : cut;
    const ArchFrames frames = tooth_frames(a.mesh, parts);
    const GumMorph morph(a.mesh, parts, method.build(a.mesh, parts));
    std::vector<Vec3> out(a.mesh.positions.size());
    double worst_dihedral = 0, worst_p99 = 0;
    auto check = [&](const std::vector<Eigen::Isometry3d>& motions, const std::string& what) {
      SCOPED_TRACE(what);
      ASSERT_TRUE(morph.apply(motions, out));
      const MorphQuality q = morph_quality(a.mesh, parts, out);
      EXPECT_EQ(q.flipped_faces, 0);
      EXPECT_EQ(q.collapsed_faces, 0);
      EXPECT_LT(test::seam_error(a.mesh, parts, motions, out), 1e-9);
      EXPECT_EQ(test::gum_self_intersections(a.mesh, parts, out), 0);
      worst_dihedral = std::max(worst_dihedral, q.max_dihedral_change_deg);
      worst_p99 = std::max(worst_p99, q.p99_dihedral_change_deg);
    };
    for (size_t t = 0; t < parts.teeth.size(); ++t) {
      for (const test::LocalMove& m : test::clinical_moves()) {
        std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
        motions[t] = test::to_motion(frames.teeth[t], m);
        check(motions, std::to_string(parts.teeth[t].fdi) + " " + m.name);
      }
    }
    // Combinations (RBF only): every tooth at once, the same move, every second tooth, or alternating.
    for (const char* mode : {"same", "every second", "alternating"}) {
      if (!rbf) break;
      for (const test::LocalMove& m : test::clinical_moves()) {
        std::vector<Eigen::Isometry3d> motions;
        for (size_t t = 0; t < parts.teeth.size(); ++t) {
          test::LocalMove mt = m;
          if (t % 2 && mode[0] == 'a') mt.shift = -mt.shift, mt.turn = -mt.turn;
          if (t % 2 && mode[0] == 'e') mt.shift.setZero(), mt.turn.setZero();
          motions.push_back(test::to_motion(frames.teeth[t], mt));
        }
        check(motions, std::string("all, ") + mode + " " + m.name);
      }
    }
    EXPECT_LT(worst_p99, 20.0);
    EXPECT_LT(worst_dihedral, rbf ? 100.0 : 120.0);  // measured 95.5° (RBF), 114.6° (harmonic)
  }
}

// Interdental papillae between two teeth moving apart stretch instead of tearing: the gum between 11
// and 21 stays valid and its edges lengthen with the gap.
TEST(MorphQuality, PapillaStretchesWhenNeighboursMoveApart) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const ArchFrames frames = tooth_frames(a.mesh, parts);
  for (const Method& method : kMethods) {
    SCOPED_TRACE(method.name);
    const GumMorph morph(a.mesh, parts, method.build(a.mesh, parts));
    std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
    // 11 and 21 each 1.5 mm distal: the gap grows by 3 mm.
    motions[0] = test::to_motion(frames.teeth[0], {"", {-1.5, 0, 0}, {}});
    motions[3] = test::to_motion(frames.teeth[3], {"", {-1.5, 0, 0}, {}});
    std::vector<Vec3> out(a.mesh.positions.size());
    ASSERT_TRUE(morph.apply(motions, out));
    const MorphQuality q = morph_quality(a.mesh, parts, out);
    EXPECT_EQ(q.flipped_faces, 0);
    EXPECT_EQ(test::gum_self_intersections(a.mesh, parts, out), 0);
    EXPECT_GT(q.max_stretch, 1.2);   // the papilla does stretch ...
    EXPECT_LT(q.max_stretch, 12.0);  // ... but no edge is torn across the gap
  }
}

// Whether crown t moved by m crosses another, still crown. `crowns` are the whole crowns of the cut as is
// (touching at their contacts), not the widened ones; the contact the scan itself shows is not counted (the
// crowns' surfaces are disjoint at rest: one gum ring apart).
bool moved_crown_collides(const std::vector<Bvh>& crowns, size_t t, const Eigen::Isometry3d& m) {
  const Pose moved{m.linear(), m.translation()};
  for (size_t u = 0; u < crowns.size(); ++u) {
    if (u != t && overlap(crowns[t], moved, crowns[u], Pose{}).overlapping) return true;
  }
  return false;
}

// The gum set-ups of docs/gum.md on a real scan: papillae widened by `papilla` mm, with or without the blend
// anchors (blend_anchors.hpp), the border fixed or following within `border_follow` mm.
struct GumSetup {
  const char* name;
  double papilla;        // mm
  bool blend;            // blend anchors on the handed-over crown parts (and by a close border when fixed)
  double border_follow;  // mm, 0 = fixed
};
constexpr GumSetup kDefaultSetup{"default", 3.5, true, 0.0};

struct PreparedScan {
  Mesh mesh;
  ArchParts cut, parts;
  std::vector<Bvh> crowns;  // the crowns as cut (not widened), for the collision check
};
PreparedScan prepare(const test::Scan& scan, const GumSetup& setup) {
  PreparedScan p;
  p.mesh = scan.mesh;
  p.cut = extract_parts(scan.mesh, scan.labels);
  p.parts = widen_papillae(p.mesh, p.cut, setup.papilla);
  EXPECT_EQ(p.cut.teeth.size(), p.parts.teeth.size());
  EXPECT_EQ(untangle_gum(p.mesh, p.parts).intersections_after, 0);  // the scan's own (t3ds: 5 pairs)
  for (const ToothPart& tooth : p.cut.teeth) p.crowns.emplace_back(tooth.crown);
  return p;
}
GumWeights setup_weights(const PreparedScan& p, const GumSetup& setup) {
  RbfMorphOptions o;
  o.border_follow_distance = setup.border_follow;
  if (setup.blend) {
    BlendAnchorOptions bo;
    if (setup.border_follow > 0) bo.border_gap = 0;  // the border moves: no straight fall to it
    o.blend_anchors = gum_blend_anchors(p.mesh, p.cut, p.parts, bo);
  }
  return rbf_gum_weights(p.mesh, p.parts, o);
}
// Farthest a crown vertex of the cut that the widening handed to the gum ends from its own tooth's motion,
// mm.
double crown_deviation(const PreparedScan& p, const std::vector<Eigen::Isometry3d>& motions,
                       const std::vector<Vec3>& out) {
  double worst = 0;
  for (size_t v = 0; v < out.size(); ++v) {
    const int t = p.cut.vertex_tooth[v];
    if (t < 0 || p.parts.vertex_tooth[v] >= 0) continue;
    worst = std::max(worst, (out[v] - motions[static_cast<size_t>(t)] * p.mesh.positions[v]).norm());
  }
  return worst;
}

// Real scans: crowns touch their neighbours, so the gum between two crowns is a strip narrower than 1 mm
// (the interdental col) that folds under any morph (~300 flips at 1 mm). In the default set-up the papillae
// are widened by 3.5 mm (papilla.hpp), the handed-over crown parts and the gum by a close border carry blend
// anchors (blend_anchors.hpp), the scan border stays fixed, and the scan's own gum self-intersections and
// folds are relaxed (untangle.hpp). Every tooth singly, every clinical move at 1/3, 2/3 and full size (1, 2,
// 3 mm and 6.7°, 13°, 20°); a move is collision-free when the moved crown (as cut, not widened) crosses no
// still crown. On both scans: NO flipped gum face and NO gum self-intersection in any collision-free move at
// any size (and no flip at all at 1 and 2 mm), the seam closed exactly, and no handed-over crown vertex more
// than 2.5 mm off its tooth's rigid motion (measured 2.27 / 2.22 mm at 3 mm; 2.48 / 2.42 mm with the
// previous default, 2 mm papillae without blend anchors). Prints one row per (scan, size) for docs/gum.md.
TEST(MorphQuality, RealScansSingleToothMovesKeepTheGumValidInTheDefaultSetup) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : {std::string("t3ds-013H18FF-upper"), std::string("iosseg-066-lower")}) {
    SCOPED_TRACE(id);
    const PreparedScan p = prepare(test::load_scan(id), kDefaultSetup);
    const ArchFrames frames = tooth_frames(p.mesh, p.parts);
    const GumMorph morph(p.mesh, p.parts, setup_weights(p, kDefaultSetup));
    std::vector<Vec3> out(p.mesh.positions.size());
    for (const int size : {1, 2, 3}) {
      int flips = 0, free_moves = 0, free_flips = 0, free_pairs = 0;
      double p99 = 0, worst = 0, deviation = 0;
      for (size_t t = 0; t < p.parts.teeth.size(); ++t) {
        for (test::LocalMove m : test::clinical_moves()) {
          m.shift *= size / 3.0;
          m.turn *= size / 3.0;
          std::vector<Eigen::Isometry3d> motions(p.parts.teeth.size(), Eigen::Isometry3d::Identity());
          motions[t] = test::to_motion(frames.teeth[t], m);
          ASSERT_TRUE(morph.apply(motions, out));
          EXPECT_LT(test::seam_error(p.mesh, p.parts, motions, out), 1e-9);
          const MorphQuality q = morph_quality(p.mesh, p.parts, out);
          flips += q.flipped_faces;
          if (size < 3) {
            EXPECT_EQ(q.flipped_faces, 0) << p.parts.teeth[t].fdi << " " << m.name << " " << size;
          }
          if (moved_crown_collides(p.crowns, t, motions[t])) continue;
          const int pairs = test::gum_self_intersections(p.mesh, p.parts, out);
          ++free_moves;
          free_flips += q.flipped_faces;
          free_pairs += pairs;
          EXPECT_EQ(q.flipped_faces, 0) << p.parts.teeth[t].fdi << " " << m.name << " " << size;
          EXPECT_EQ(pairs, 0) << p.parts.teeth[t].fdi << " " << m.name << " " << size;
          p99 = std::max(p99, q.p99_dihedral_change_deg);
          worst = std::max(worst, q.max_dihedral_change_deg);
          deviation = std::max(deviation, crown_deviation(p, motions, out));
        }
      }
      std::printf(
          "%s default %d mm: flips %d over %zu moves; collision-free: %d moves, %d flips, %d gum "
          "self-intersections, p99 / worst dihedral change %.1f° / %.0f°, crown deviation %.2f mm\n",
          id.c_str(), size, flips, p.parts.teeth.size() * test::clinical_moves().size(), free_moves,
          free_flips, free_pairs, p99, worst, deviation);
      EXPECT_GE(free_moves, 100) << size << " mm";  // measured 101-121
      EXPECT_LT(p99, 16.0) << size << " mm";        // measured 12.7° / 14.3° at 3 mm
      EXPECT_LE(deviation, 2.5) << size << " mm";
    }
  }
}

// Real scans cut close to a last molar (the two worst of the sample of docs/gum.md with a fixed border):
// with the border following within 6 mm (RbfMorphOptions::border_follow_distance, an opt-in: the issue
// asks for a fixed border) and the papilla blend anchors, no flip and no gum self-intersection in any
// collision-free 3 mm / 20° move.
TEST(MorphQuality, CloseCutScansKeepTheGumValidWhenTheBorderFollows) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const GumSetup follows{"border follows", 3.5, true, 6.0};
  for (const std::string& id : {std::string("iosseg-048-lower"), std::string("iosseg-081-lower")}) {
    SCOPED_TRACE(id);
    const PreparedScan p = prepare(test::load_scan(id), follows);
    const ArchFrames frames = tooth_frames(p.mesh, p.parts);
    const GumMorph morph(p.mesh, p.parts, setup_weights(p, follows));
    std::vector<Vec3> out(p.mesh.positions.size());
    int free_moves = 0;
    for (size_t t = 0; t < p.parts.teeth.size(); ++t) {
      for (const test::LocalMove& m : test::clinical_moves()) {
        std::vector<Eigen::Isometry3d> motions(p.parts.teeth.size(), Eigen::Isometry3d::Identity());
        motions[t] = test::to_motion(frames.teeth[t], m);
        if (moved_crown_collides(p.crowns, t, motions[t])) continue;
        ++free_moves;
        ASSERT_TRUE(morph.apply(motions, out));
        EXPECT_LT(test::seam_error(p.mesh, p.parts, motions, out), 1e-9);
        EXPECT_EQ(morph_quality(p.mesh, p.parts, out).flipped_faces, 0)
            << p.parts.teeth[t].fdi << " " << m.name;
        EXPECT_EQ(test::gum_self_intersections(p.mesh, p.parts, out), 0)
            << p.parts.teeth[t].fdi << " " << m.name;
      }
    }
    EXPECT_GE(free_moves, 80);
  }
}

// The sample scans of docs/gum.md (every 20th non-alsh scan).
const std::string kSampleScans[] = {"iosseg-048-lower",   "iosseg-068-lower", "iosseg-081-lower",
                                    "iosseg-093-lower",   "iosseg-011-upper", "iosseg-033-upper",
                                    "t3ds-01A6HAN6-upper"};
// Per vertex: 1 on the scan border (a boundary loop).
std::vector<char> scan_border(const Mesh& mesh) {
  std::vector<char> border(mesh.positions.size(), 0);
  for (const auto& loop : boundary_loops(mesh, MeshTopology(mesh)))
    for (int v : loop) border[static_cast<size_t>(v)] = 1;
  return border;
}

// The sample of docs/gum.md (every 20th non-alsh scan: the five cut 1-4 mm behind or below a molar's margin,
// iosseg-033-upper and t3ds-01A6HAN6-upper, whose folds lie away from any border), default set-up with the
// border fixed, run as `orthoset deform` does (GumDeformer: the morph,
// the border release where BorderFeasibility calls the move infeasible, the FoldRelaxer): EVERY
// collision-free 3 mm / 20° single-tooth move keeps every gum face unflipped and free of self-intersections,
// the seam exact. In a feasible move the whole scan border is bit-exact; in an infeasible one (a margin
// advances toward a fixed border point by more than 0.9 of the band between them) only the border vertices of
// the offending tooth's release move (within 6 mm of its margin), its pass with the released border is within
// the limit, and the rest of the border is bit-exact. The infeasible moves are printed (tooth, move, pass,
// band, advance, the release's share, border vertices moved and how far, the pass left) for docs/gum.md.
TEST(MorphQuality, SampleScansWithTheBorderFixedKeepTheGumValidInEveryMove) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  int feasible_moves = 0, infeasible_moves = 0;
  for (const std::string& id : kSampleScans) {
    SCOPED_TRACE(id);
    const PreparedScan p = prepare(test::load_scan(id), kDefaultSetup);
    const ArchFrames frames = tooth_frames(p.mesh, p.parts);
    GumDeformer deformer(p.mesh, p.parts, setup_weights(p, kDefaultSetup));
    const std::vector<char> border = scan_border(p.mesh);
    std::vector<Vec3> out(p.mesh.positions.size());
    int relaxed = 0, released_vertices = 0;
    double max_shift = 0;
    // Crown deviation over the moves, with and without the relaxer and the release.
    double deviation = 0, deviation_morph = 0;
    for (size_t t = 0; t < p.parts.teeth.size(); ++t) {
      for (const test::LocalMove& m : test::clinical_moves()) {
        std::vector<Eigen::Isometry3d> motions(p.parts.teeth.size(), Eigen::Isometry3d::Identity());
        motions[t] = test::to_motion(frames.teeth[t], m);
        if (moved_crown_collides(p.crowns, t, motions[t])) continue;
        ASSERT_TRUE(deformer.morph().apply(motions, out));
        deviation_morph = std::max(deviation_morph, crown_deviation(p, motions, out));
        const GumUpdateResult r = deformer.update(motions, out);
        ASSERT_TRUE(r.ok);
        deviation = std::max(deviation, crown_deviation(p, motions, out));
        relaxed += r.relax.resolved;
        const int flips = morph_quality(p.mesh, p.parts, out).flipped_faces;
        const int pairs = test::gum_self_intersections(p.mesh, p.parts, out);
        EXPECT_EQ(flips, 0) << p.parts.teeth[t].fdi << " " << m.name;
        EXPECT_EQ(pairs, 0) << p.parts.teeth[t].fdi << " " << m.name;
        EXPECT_LT(test::seam_error(p.mesh, p.parts, motions, out), 1e-9);
        EXPECT_TRUE(r.feasible);
        std::vector<char> may_move(out.size(), 0);
        if (!r.fixed_border.feasible) {
          ++infeasible_moves;
          EXPECT_EQ(r.fixed_border.worst.tooth, static_cast<int>(t));
          ASSERT_EQ(r.released.size(), 1u) << p.parts.teeth[t].fdi << " " << m.name;
          const ReleasedBorder& b = r.released[0];
          EXPECT_EQ(b.tooth, static_cast<int>(t));
          EXPECT_LE(b.released.pass, deformer.feasibility().limit());
          EXPECT_GT(b.border_vertices, 0);
          for (int v : deformer.released_border(b.tooth)) {
            may_move[static_cast<size_t>(v)] = 1;
            // within the release distance of the tooth's margin
            double d = 1e9;
            for (int q : p.parts.teeth[t].margin)
              d = std::min(
                  d, (p.mesh.positions[static_cast<size_t>(v)] - p.mesh.positions[static_cast<size_t>(q)])
                         .norm());
            EXPECT_LT(d, 6.0 + 1e-9);
          }
          released_vertices += b.border_vertices;
          max_shift = std::max(max_shift, b.max_shift);
          std::printf(
              "%s %d %s: infeasible with the border fixed, pass %.2f (margin advances %.2f mm toward a "
              "border "
              "point %.2f mm away); released %.2f: %d border vertices moved, at most %.2f mm, pass left "
              "%.2f; "
              "flips %d, gum self-intersections %d\n",
              id.c_str(), p.parts.teeth[t].fdi, m.name.c_str(), b.fixed.pass, b.fixed.toward, b.fixed.band,
              b.share, b.border_vertices, b.max_shift, b.released.pass, flips, pairs);
        } else {
          ++feasible_moves;
          EXPECT_TRUE(r.released.empty());
        }
        int border_moved = 0;
        for (size_t v = 0; v < out.size(); ++v)
          border_moved += border[v] && !may_move[v] && out[v] != p.mesh.positions[v];
        EXPECT_EQ(border_moved, 0) << p.parts.teeth[t].fdi << " " << m.name;
      }
    }
    std::printf("%s: crown deviation %.2f mm (the morph alone %.2f mm)\n", id.c_str(), deviation,
                deviation_morph);
    // The relaxer may move handed-over crown vertices (they are free gum): measured +0.33 mm on
    // iosseg-093-lower (3.24 against 2.91 mm, its 48 lingual moves), 0 on the other four; round 9's anchors
    // (blend_anchors.hpp) +0.41 mm there (3.47 against 3.05 mm).
    EXPECT_LE(deviation, deviation_morph + 0.45);
    std::printf("%s: %d folded patches relaxed away; released border: %d vertex moves, at most %.2f mm\n",
                id.c_str(), relaxed, released_vertices, max_shift);
  }
  std::printf("sample scans: %d feasible collision-free moves, %d infeasible\n", feasible_moves,
              infeasible_moves);
  EXPECT_GE(feasible_moves + infeasible_moves, 550);  // measured 554 (384 on the five close-cut scans)
  EXPECT_GE(infeasible_moves, 20);                    // measured 27: the release is exercised
}

// Real scans, several teeth at once in the default set-up: every tooth the same clinical move (full size:
// 3 mm / 20°), or every second tooth (both parities) with its neighbours still. In every such arrangement
// where no two crowns (as cut, moved) cross, no gum face flips and no gum face intersects another. Neighbours
// moving in opposite directions (6 mm / 40° between them) are printed, not asserted (docs/gum.md).
TEST(MorphQuality, RealScansWholeArchCombinationsKeepTheGumValidInTheDefaultSetup) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : {std::string("t3ds-013H18FF-upper"), std::string("iosseg-066-lower")}) {
    SCOPED_TRACE(id);
    const PreparedScan p = prepare(test::load_scan(id), kDefaultSetup);
    const ArchFrames frames = tooth_frames(p.mesh, p.parts);
    const GumMorph morph(p.mesh, p.parts, setup_weights(p, kDefaultSetup));
    std::vector<Vec3> out(p.mesh.positions.size());
    int checked = 0;
    for (const char* mode : {"same", "even", "odd", "alternating"}) {
      for (const test::LocalMove& m : test::clinical_moves()) {
        SCOPED_TRACE(std::string(mode) + " " + m.name);
        std::vector<Eigen::Isometry3d> motions;
        for (size_t t = 0; t < p.parts.teeth.size(); ++t) {
          test::LocalMove mt = m;
          const bool odd = t % 2 == 1;
          const std::string_view md(mode);
          if ((md == "even" && odd) || (md == "odd" && !odd)) mt.shift.setZero(), mt.turn.setZero();
          if (md == "alternating" && odd) mt.shift = -mt.shift, mt.turn = -mt.turn;
          motions.push_back(test::to_motion(frames.teeth[t], mt));
        }
        bool collision = false;
        for (size_t a = 0; a < p.crowns.size() && !collision; ++a) {
          for (size_t b = a + 1; b < p.crowns.size() && !collision; ++b) {
            collision = overlap(p.crowns[a], Pose{motions[a].linear(), motions[a].translation()}, p.crowns[b],
                                Pose{motions[b].linear(), motions[b].translation()})
                            .overlapping;
          }
        }
        if (collision) continue;
        ASSERT_TRUE(morph.apply(motions, out));
        EXPECT_LT(test::seam_error(p.mesh, p.parts, motions, out), 1e-9);
        const MorphQuality q = morph_quality(p.mesh, p.parts, out);
        const int pairs = test::gum_self_intersections(p.mesh, p.parts, out);
        std::printf("%s %s %s: flips %d, gum self-intersections %d, p99 dihedral change %.1f°\n", id.c_str(),
                    mode, m.name.c_str(), q.flipped_faces, pairs, q.p99_dihedral_change_deg);
        if (std::string_view(mode) == "alternating") continue;
        EXPECT_EQ(q.flipped_faces, 0);
        EXPECT_EQ(pairs, 0);
        EXPECT_LT(q.p99_dihedral_change_deg, 25.0);
        ++checked;
      }
    }
    EXPECT_GE(checked, 8);  // collision-free arrangements checked
  }
}

// A whole-arch combination: per tooth (ArchParts order) its clinical move in its own frame.
struct ArchCombination {
  const char* name;
  test::LocalMove (*move)(size_t t);  // tooth index -> move
};
const ArchCombination kArchCombinations[] = {
    {"all intrusion 3 + tip 20°",
     [](size_t) {
       return test::LocalMove("", {0, 0, -3}, {0, 20, 0});
     }},
    {"all extrusion 3 + torque 20°",
     [](size_t) {
       return test::LocalMove("", {0, 0, 3}, {20, 0, 0});
     }},
    {"all rotation 20° + buccal 3",
     [](size_t) {
       return test::LocalMove("", {0, 3, 0}, {0, 0, 20});
     }},
    {"all rotation -20° + lingual 3",
     [](size_t) {
       return test::LocalMove("", {0, -3, 0}, {0, 0, -20});
     }},
    {"all intrusion 2 + lingual 2 + torque -20° + tip -10°",
     [](size_t) {
       return test::LocalMove("", {0, -2, -2}, {-20, -10, 0});
     }},
    {"all mesial 3 + tip -20° + rotation 10°",
     [](size_t) {
       return test::LocalMove("", {3, 0, 0}, {0, -20, 10});
     }},
    {"alternating ±(intrusion 3 + tip 20°)",
     [](size_t t) {
       const double s = t % 2 ? -1.0 : 1.0;
       return test::LocalMove("", {0, 0, -3 * s}, {0, 20 * s, 0});
     }},
    {"alternating ±(buccal 3 + rotation 20°)",
     [](size_t t) {
       const double s = t % 2 ? -1.0 : 1.0;
       return test::LocalMove("", {0, 3 * s, 0}, {0, 0, 20 * s});
     }},
    {"each tooth another clinical move", [](size_t t) { return test::clinical_moves()[t % 9]; }},
    {"each tooth another clinical move, signs alternating in pairs",
     [](size_t t) {
       test::LocalMove m = test::clinical_moves()[(4 * t + 1) % 9];
       if ((t / 2) % 2) m.shift = -m.shift, m.turn = -m.turn;
       return m;
     }},
};

// The interpolated rigid motion (collision/rigid_motion.hpp) from rest to `m` about the tooth origin `pivot`.
RigidMotion rigid_motion_of(const Eigen::Isometry3d& m, const Vec3& pivot) {
  const Eigen::AngleAxisd aa(m.linear());
  RigidMotion r;
  r.pivot = pivot;
  r.axis = aa.axis();
  r.angle_deg = aa.angle() * 180.0 / M_PI;
  r.translation = m * pivot - pivot;
  return r;
}
Eigen::Isometry3d isometry_at(const RigidMotion& m, double t) {
  const Pose p = pose_at(m, Pose{}, t);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = p.rotation;
  out.translation() = p.translation;
  return out;
}

// Every tooth follows its interpolated rigid motion from rest (collision/time_of_contact.hpp) and stops where
// its crown (as cut) first touches another crown, moving or stopped: per tooth, the share (0..1] of its
// motion it makes (1: it never touches one). Event by event: the earliest contact among the pairs with a
// moving tooth stops both (or the moving one); the rest go on from there.
std::vector<double> shares_to_first_contact(const std::vector<Bvh>& crowns,
                                            const std::vector<RigidMotion>& paths) {
  const size_t n = crowns.size();
  std::vector<double> share(n, 1.0);
  std::vector<char> moving(n, 1);
  double now = 0.0;
  for (;;) {
    // The rest of each tooth's path from `now`: the same axis through the pivot moved by now * translation.
    std::vector<MovingBody> bodies(n);
    for (size_t t = 0; t < n; ++t) {
      const RigidMotion& m = paths[t];
      bodies[t].bvh = &crowns[t];
      bodies[t].start = pose_at(m, Pose{}, moving[t] ? now : share[t]);
      if (moving[t]) {
        bodies[t].motion = m;
        bodies[t].motion.pivot = m.pivot + now * m.translation;
        bodies[t].motion.angle_deg = (1.0 - now) * m.angle_deg;
        bodies[t].motion.translation = (1.0 - now) * m.translation;
      } else {
        bodies[t].motion = RigidMotion{};
        bodies[t].motion.angle_deg = 0.0;
      }
    }
    double first = 1.0;
    std::vector<std::pair<size_t, size_t>> hits;
    for (size_t a = 0; a < n; ++a) {
      for (size_t b = a + 1; b < n; ++b) {
        if (!moving[a] && !moving[b]) continue;
        ContactQuery q;
        q.gap = 0.01;  // mm: stopped just short of touching
        const ContactResult c = time_of_contact(bodies[a], bodies[b], q);
        if (!c.hit) continue;
        const double at = now + c.toi * (1.0 - now);
        if (at < first) first = at, hits.clear();
        if (at <= first) hits.emplace_back(a, b);
      }
    }
    if (hits.empty()) return share;
    now = first;
    for (const auto& [a, b] : hits) {
      for (size_t t : {a, b}) {
        if (moving[t]) moving[t] = 0, share[t] = now;
      }
    }
  }
}

// Neighbouring teeth (crowns as cut whose margins come within 1.5 mm) and, per pair, the margin points of
// each within 3 mm of the other's margin: where the papilla between them is sheared.
struct Neighbours {
  size_t a, b;
  std::vector<int> near;  // arch vertices: margin points of a near b's margin and of b near a's
};
std::vector<Neighbours> neighbours(const PreparedScan& p) {
  std::vector<Neighbours> out;
  auto distance = [&](int v, const ToothPart& t) {
    double d = 1e300;
    for (int q : t.margin)
      d = std::min(
          d, (p.mesh.positions[static_cast<size_t>(v)] - p.mesh.positions[static_cast<size_t>(q)]).norm());
    return d;
  };
  for (size_t a = 0; a < p.cut.teeth.size(); ++a) {
    for (size_t b = a + 1; b < p.cut.teeth.size(); ++b) {
      Neighbours n{a, b, {}};
      double closest = 1e300;
      for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
        for (int v : p.cut.teeth[from].margin) {
          const double d = distance(v, p.cut.teeth[to]);
          closest = std::min(closest, d);
          if (d < 3.0) n.near.push_back(v);
        }
      }
      if (closest < 1.5) out.push_back(std::move(n));
    }
  }
  return out;
}
// How far apart the motions of two neighbours carry the margin points between them, mm: the shear of
// their papilla.
double papilla_shear(const PreparedScan& p, const Neighbours& n,
                     const std::vector<Eigen::Isometry3d>& motions) {
  double worst = 0.0;
  for (int v : n.near) {
    const Vec3& x = p.mesh.positions[static_cast<size_t>(v)];
    worst = std::max(worst, (motions[n.a] * x - motions[n.b] * x).norm());
  }
  return worst;
}

// The seven sample scans (five cut close to a molar), default set-up with the border fixed, run as `orthoset
// deform` runs it (GumDeformer), whole-arch combinations of 3 mm / 20° moves (kArchCombinations: all teeth
// intruded and tipped, extruded and torqued, rotated about the long axis and moved bucco-lingually, mixed,
// signs alternating, a different move per tooth). Every tooth follows its interpolated rigid motion and stops
// where its crown first touches another crown (shares_to_first_contact, collision/time_of_contact.hpp), so no
// two crowns (as cut) cross, which is asserted with the collision module's overlap. In every combination: NO
// flipped gum face and NO gum self-intersection, the move feasible after the release, the seam exact, the
// scan border bit-exact except the border vertices of the teeth whose border release GumDeformer applied (all
// within 6 mm of that tooth's margin, their pass after it within the limit). That includes neighbours
// alternating ±(buccal 3 + rotation 20°), a bucco-lingual scissor of two neighbours 6 mm / 40° apart that do
// not touch (round 8 left 145 and 46 crossing gum face pairs on iosseg-011-upper and t3ds-01A6HAN6-upper;
// round 9's interdental anchors and denser papilla anchors, blend_anchors.hpp, docs/gum.md). Prints one row
// per combination: per-tooth shares, the worst papilla shear (the relative motion of two neighbours at the
// margin points between them) against the largest a single-tooth move gives that pair, released teeth with
// the border vertices moved, flips and crossings.
struct CombinationCounts {
  int asserted = 0, released = 0;  // combinations checked, and those with a border release
};
CombinationCounts check_whole_arch_combinations(std::span<const std::string> scans) {
  CombinationCounts counts;
  int& asserted = counts.asserted;
  int& released_combinations = counts.released;
  for (const std::string& id : scans) {
    SCOPED_TRACE(id);
    const PreparedScan p = prepare(test::load_scan(id), kDefaultSetup);
    const ArchFrames frames = tooth_frames(p.mesh, p.parts);
    GumDeformer deformer(p.mesh, p.parts, setup_weights(p, kDefaultSetup));
    const std::vector<char> border = scan_border(p.mesh);
    // Per neighbour pair: the largest shear a single-tooth clinical move of either gives it.
    const std::vector<Neighbours> pairs = neighbours(p);
    std::vector<double> single(pairs.size(), 0.0);
    for (size_t k = 0; k < pairs.size(); ++k) {
      for (size_t t : {pairs[k].a, pairs[k].b}) {
        for (const test::LocalMove& m : test::clinical_moves()) {
          std::vector<Eigen::Isometry3d> motions(p.parts.teeth.size(), Eigen::Isometry3d::Identity());
          motions[t] = test::to_motion(frames.teeth[t], m);
          single[k] = std::max(single[k], papilla_shear(p, pairs[k], motions));
        }
      }
    }
    std::vector<Vec3> out(p.mesh.positions.size());
    for (const ArchCombination& combo : kArchCombinations) {
      SCOPED_TRACE(combo.name);
      std::vector<RigidMotion> paths;
      for (size_t t = 0; t < p.parts.teeth.size(); ++t)
        paths.push_back(
            rigid_motion_of(test::to_motion(frames.teeth[t], combo.move(t)), frames.teeth[t].origin));
      const std::vector<double> shares = shares_to_first_contact(p.crowns, paths);
      std::vector<Eigen::Isometry3d> motions;
      std::string share_text;
      for (size_t t = 0; t < paths.size(); ++t) {
        motions.push_back(isometry_at(paths[t], shares[t]));
        share_text += fmt::format(" {}:{:.2f}", p.parts.teeth[t].fdi, shares[t]);
      }
      for (size_t a = 0; a < p.crowns.size(); ++a) {
        for (size_t b = a + 1; b < p.crowns.size(); ++b) {
          EXPECT_FALSE(overlap(p.crowns[a], Pose{motions[a].linear(), motions[a].translation()}, p.crowns[b],
                               Pose{motions[b].linear(), motions[b].translation()})
                           .overlapping)
              << p.parts.teeth[a].fdi << " " << p.parts.teeth[b].fdi;
        }
      }
      double shear = 0.0, single_shear = 0.0;  // mm: the worst pair's, and what a single move gives it
      for (size_t k = 0; k < pairs.size(); ++k) {
        if (const double x = papilla_shear(p, pairs[k], motions); x > shear)
          shear = x, single_shear = single[k];
      }
      const auto start = std::chrono::steady_clock::now();
      const GumUpdateResult r = deformer.update(motions, out);
      const double update_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      EXPECT_TRUE(r.ok);
      if (!r.ok) continue;
      const MorphQuality q = morph_quality(p.mesh, p.parts, out);
      const int crossings = test::gum_self_intersections(p.mesh, p.parts, out);
      std::vector<char> may_move(out.size(), 0);
      std::string released;
      for (const ReleasedBorder& b : r.released) {
        for (int v : deformer.released_border(b.tooth)) {
          may_move[static_cast<size_t>(v)] = 1;
          double d = 1e300;
          for (int m : p.parts.teeth[static_cast<size_t>(b.tooth)].margin)
            d = std::min(
                d,
                (p.mesh.positions[static_cast<size_t>(v)] - p.mesh.positions[static_cast<size_t>(m)]).norm());
          EXPECT_LT(d, 6.0 + 1e-9);
        }
        EXPECT_LE(b.released.pass, deformer.feasibility().limit());
        released += fmt::format(" {} ({} border vertices moved, at most {:.2f} mm; pass {:.2f} -> {:.2f})",
                                p.parts.teeth[static_cast<size_t>(b.tooth)].fdi, b.border_vertices,
                                b.max_shift, b.fixed.pass, b.released.pass);
      }
      released_combinations += !r.released.empty();
      int border_moved = 0;
      for (size_t v = 0; v < out.size(); ++v)
        border_moved += border[v] && !may_move[v] && out[v] != p.mesh.positions[v];
      EXPECT_EQ(border_moved, 0);
      EXPECT_LT(test::seam_error(p.mesh, p.parts, motions, out), 1e-9);
      std::printf(
          "%s, %s:%s; papilla shear %.2f mm (single moves up to %.2f mm); flips %d, gum self-intersections "
          "%d, "
          "p99 / worst dihedral change %.1f° / %.0f°; update %.1f ms wall; released:%s\n",
          id.c_str(), combo.name, share_text.c_str(), shear, single_shear, q.flipped_faces, crossings,
          q.p99_dihedral_change_deg, q.max_dihedral_change_deg, update_ms,
          released.empty() ? " none" : released.c_str());
      EXPECT_TRUE(r.feasible);
      EXPECT_FALSE(r.crossings_unchecked);  // every relaxed patch and released tooth's gum was checked
      EXPECT_EQ(q.flipped_faces, 0);
      ++asserted;
      EXPECT_EQ(crossings, 0);
    }
  }
  std::printf("whole-arch combinations: %d asserted, %d with a border release\n", asserted,
              released_combinations);
  return counts;
}

TEST(MorphQuality, SampleScansWholeArchCombinationsWithTheBorderFixed) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const CombinationCounts c = check_whole_arch_combinations(kSampleScans);
  EXPECT_EQ(c.asserted, 70);  // 10 combinations x 7 scans
  EXPECT_GE(c.released, 10);  // the release is exercised
}

// Six scans that no parameter of the default set-up was tuned on (held out, round 10; ~8 s): the same check
// of the same 10 combinations, all 60 clean. The last one cleared (round 11) was the bucco-lingual scissor on
// t3ds-01EDMPPZ-upper (no tooth touches, so every tooth makes its whole 3 mm / 20° move; the morph folds 40
// gum faces between 22, 23 and 24, the FoldRelaxer's unfold laid them over each other, 217 crossing pairs):
// FoldRelaxer::untangle's line search (fold_relax.hpp) now leaves none.
const std::string kHeldOutScans[] = {"iosseg-035-lower", "iosseg-048-upper", "iosseg-068-upper",
                                     "iosseg-081-upper", "iosseg-093-upper", "t3ds-01EDMPPZ-upper"};
TEST(MorphQuality, HeldOutScansWholeArchCombinationsWithTheBorderFixed) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const CombinationCounts c = check_whole_arch_combinations(kHeldOutScans);
  EXPECT_EQ(c.asserted, 60);  // 10 combinations x 6 scans
}

// The sample table of docs/gum.md: every 20th scan of ../shared/data/scans that is not an alsh scan (those
// need welding first), single-tooth clinical moves at 3 mm / 20°, RBF, in four set-ups: the previous default
// (2 mm papillae), the previous flip-free set-up (3.5 mm, border following within 6 mm), the default (3.5 mm
// with blend anchors, border fixed) and the default with the border following. Prints collision-free flips
// and gum self-intersections, the share of crown faces handed to the gum and the largest deviation of a
// handed-over crown vertex from its tooth's rigid motion; for the default set-up also the flips and
// self-intersections as GumDeformer leaves them (the border release of an infeasible move, the FoldRelaxer),
// split into feasible and infeasible moves (border_feasibility.hpp; docs/gum.md, gum6 and gum7). DISABLED: a
// measurement, not a property (about 10 minutes of CPU); run with --gtest_also_run_disabled_tests
// --gtest_filter='MorphQuality.DISABLED_SampleScans*'.
TEST(MorphQuality, DISABLED_SampleScansFlipsBySetup) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  std::vector<std::string> ids;
  for (const auto& entry : std::filesystem::directory_iterator(test::scans_dir())) {
    if (entry.path().extension() == ".ply") ids.push_back(entry.path().stem().string());
  }
  std::sort(ids.begin(), ids.end());
  const GumSetup setups[] = {{"2 mm (gum4 default)", 2.0, false, 0.0},
                             {"3.5 mm + border follows (gum4 flip-free)", 3.5, false, 6.0},
                             kDefaultSetup,
                             {"default + border follows", 3.5, true, 6.0}};
  for (size_t k = 0; k < ids.size(); k += 20) {
    const std::string& id = ids[k];
    if (id.rfind("alsh", 0) == 0) continue;
    const test::Scan scan = test::load_scan(id);
    for (const GumSetup& setup : setups) {
      const PreparedScan p = prepare(scan, setup);
      const ArchFrames frames = tooth_frames(p.mesh, p.parts);
      const GumMorph morph(p.mesh, p.parts, setup_weights(p, setup));
      std::vector<Vec3> out(p.mesh.positions.size());
      // The default set-up also as `orthoset deform` runs it: GumDeformer (the morph, the border release of
      // an infeasible move, the FoldRelaxer), the moves split by BorderFeasibility.
      const bool relaxed_too = setup.name == kDefaultSetup.name;
      GumDeformer deformer(p.mesh, p.parts, morph.weights());
      int feasible = 0, feasible_flips = 0, feasible_pairs = 0, infeasible = 0, infeasible_flips = 0,
          infeasible_pairs = 0;
      int flips = 0, pairs = 0;
      double deviation = 0, handed = 0, crown_faces = 0;
      for (size_t f = 0; f < p.cut.face_label.size(); ++f) {
        crown_faces += p.cut.face_label[f] != 0;
        handed += p.cut.face_label[f] != p.parts.face_label[f];
      }
      for (size_t t = 0; t < p.parts.teeth.size(); ++t) {
        for (const test::LocalMove& m : test::clinical_moves()) {
          std::vector<Eigen::Isometry3d> motions(p.parts.teeth.size(), Eigen::Isometry3d::Identity());
          motions[t] = test::to_motion(frames.teeth[t], m);
          if (moved_crown_collides(p.crowns, t, motions[t])) continue;
          ASSERT_TRUE(morph.apply(motions, out));
          flips += morph_quality(p.mesh, p.parts, out).flipped_faces;
          pairs += test::gum_self_intersections(p.mesh, p.parts, out);
          deviation = std::max(deviation, crown_deviation(p, motions, out));
          if (!relaxed_too) continue;
          const GumUpdateResult r = deformer.update(motions, out);
          const int f = morph_quality(p.mesh, p.parts, out).flipped_faces;
          const int x = test::gum_self_intersections(p.mesh, p.parts, out);
          if (r.fixed_border.feasible) {
            ++feasible, feasible_flips += f, feasible_pairs += x;
          } else {
            ++infeasible, infeasible_flips += f, infeasible_pairs += x;
          }
        }
      }
      if (relaxed_too) {
        std::printf(
            "%s default as deformed (release + fold relaxer): feasible moves %d: flips %d, gum "
            "self-intersections %d; infeasible moves (border released) %d: flips %d, gum self-intersections "
            "%d\n",
            id.c_str(), feasible, feasible_flips, feasible_pairs, infeasible, infeasible_flips,
            infeasible_pairs);
      }
      std::printf(
          "%s %s: collision-free flips %d, gum self-intersections %d; crown faces handed %.1f %%, crown "
          "deviation %.2f mm\n",
          id.c_str(), setup.name, flips, pairs, 100.0 * handed / crown_faces, deviation);
    }
  }
}

}  // namespace
}  // namespace orthoset
