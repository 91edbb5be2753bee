// The quality properties for every morph method, on the synthetic arch and on real scans.
#include "orthoset/gum/morph_quality.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <string_view>

#include "gum/morph_properties.hpp"
#include "orthoset/collision/overlap.hpp"
#include "orthoset/gum/harmonic_morph.hpp"
#include "orthoset/gum/papilla.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/gum/untangle.hpp"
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
TEST(MorphQuality, SyntheticArchClinicalMovesKeepTheGumValid) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  const ArchFrames frames = tooth_frames(a.mesh, parts);
  for (const Method& method : {kMethods[0], kMethods[1]}) {
    SCOPED_TRACE(method.name);
    const bool rbf = method.name == std::string("rbf");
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

// Real scans: crowns touch their neighbours, so the gum between two crowns is a strip narrower than 1 mm
// (the interdental col) that folds under any morph (~300 flips at 1 mm). The papillae are widened
// (papilla.hpp) and the scan's own gum self-intersections relaxed (untangle.hpp); then every tooth singly,
// every clinical move at 1/3, 2/3 and full size (1, 2, 3 mm and 6.7°, 13°, 20°), and the seam stays closed
// exactly. A move is collision-free when the moved crown (as cut, not widened) crosses no still crown.
// Two set-ups:
// - the default (2 mm papillae, scan border fixed): no flip up to 2 mm / 13° for the RBF morph (the
//   biharmonic one up to 1 mm), at most 3 moves with gum self-intersections at 2 mm (t3ds, 9 pairs), and at
//   3 mm / 20° 21 (t3ds) / 33 (iosseg) flipped faces in the collision-free moves: the papilla sheared 3 mm
//   across 2-4 mm and, for 37 of iosseg, the gum 4 mm between its margin and the fixed border;
// - the flip-free one (3.5 mm papillae, the border within 6 mm of a margin following its tooth in part,
//   RbfMorphOptions::border_follow_distance): NO flipped face and NO gum self-intersection in any
//   collision-free move of either scan at any size, nor at 3 mm / 20° on two more scans. Its cost
//   (docs/gum.md): 59-60 % of the crown faces are handed to the gum and bend with it (up to 4.9 mm off their
//   tooth's rigid motion at 3 mm).
// Prints one row per (scan, set-up, method, size) for docs/gum.md.
TEST(MorphQuality, RealScansSingleToothMovesKeepTheGumValidWithWidenedPapillae) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  struct Setup {
    const char* name;
    double papilla;        // mm
    double border_follow;  // mm
    bool flip_free;
  };
  const Setup setups[] = {{"default", 2.0, 0.0, false}, {"flip-free", 3.5, 6.0, true}};
  // Two more scans from the sample of docs/gum.md (the two worst in the default set-up there: 189 / 138
  // collision-free flips at 3 mm), flip-free set-up at 3 mm only.
  const std::string extra_scans[] = {"iosseg-048-lower", "iosseg-081-lower"};
  for (const std::string& id : {std::string("t3ds-013H18FF-upper"), std::string("iosseg-066-lower"),
                                extra_scans[0], extra_scans[1]}) {
    SCOPED_TRACE(id);
    const bool extra = id == extra_scans[0] || id == extra_scans[1];
    const test::Scan scan = test::load_scan(id);
    const ArchParts cut = extract_parts(scan.mesh, scan.labels);
    std::vector<Bvh> crowns;
    for (const ToothPart& tooth : cut.teeth) crowns.emplace_back(tooth.crown);
    for (const Setup& setup : setups) {
      if (extra && !setup.flip_free) continue;
      SCOPED_TRACE(setup.name);
      Mesh mesh = scan.mesh;
      const ArchParts parts = widen_papillae(mesh, cut, setup.papilla);
      ASSERT_EQ(cut.teeth.size(), parts.teeth.size());
      ASSERT_EQ(untangle_gum(mesh, parts).intersections_after, 0);  // the scan's own (t3ds: 5 pairs)
      const ArchFrames frames = tooth_frames(mesh, parts);
      std::vector<Method> methods;
      if (setup.flip_free) {
        methods.push_back({"rbf", [](const Mesh& m, const ArchParts& p) {
                             RbfMorphOptions o;
                             o.border_follow_distance = 6.0;
                             return rbf_gum_weights(m, p, o);
                           }});
      } else {
        methods = {kMethods[0], kMethods[2]};
      }
      for (const Method& method : methods) {
        SCOPED_TRACE(method.name);
        const bool rbf = method.name == std::string("rbf");
        const GumMorph morph(mesh, parts, method.build(mesh, parts));
        std::vector<Vec3> out(mesh.positions.size());
        for (const int size : {1, 2, 3}) {
          if (extra && size != 3) continue;
          int flips = 0, gum_faces = 0, free_moves = 0, free_flips = 0, free_intersections = 0,
              intersections = 0;
          double p99 = 0;
          const bool count_intersections = rbf && (setup.flip_free || size == 2);
          for (size_t t = 0; t < parts.teeth.size(); ++t) {
            for (test::LocalMove m : test::clinical_moves()) {
              m.shift *= size / 3.0;
              m.turn *= size / 3.0;
              std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
              motions[t] = test::to_motion(frames.teeth[t], m);
              ASSERT_TRUE(morph.apply(motions, out));
              EXPECT_LT(test::seam_error(mesh, parts, motions, out), 1e-9);
              const MorphQuality q = morph_quality(mesh, parts, out);
              const bool free = !moved_crown_collides(crowns, t, motions[t]);
              const int pairs = count_intersections ? test::gum_self_intersections(mesh, parts, out) : 0;
              flips += q.flipped_faces;
              intersections += pairs;
              if (free) {
                ++free_moves;
                free_flips += q.flipped_faces;
                free_intersections += pairs;
                if (setup.flip_free) {
                  EXPECT_EQ(q.flipped_faces, 0) << parts.teeth[t].fdi << " " << m.name;
                  EXPECT_EQ(pairs, 0) << parts.teeth[t].fdi << " " << m.name;
                }
              }
              gum_faces = q.gum_faces;
              p99 = std::max(p99, q.p99_dihedral_change_deg);
            }
          }
          const double scenarios = static_cast<double>(parts.teeth.size() * test::clinical_moves().size());
          std::printf(
              "%s %s %s %d mm: flips %d over %.0f moves (%d gum faces); %d in the %d collision-free moves; "
              "p99 "
              "dihedral change %.1f°%s\n",
              id.c_str(), setup.name, method.name, size, flips, scenarios, gum_faces, free_flips, free_moves,
              p99,
              count_intersections ? fmt::format(", gum self-intersections {} ({} collision-free)",
                                                intersections, free_intersections)
                                        .c_str()
                                  : "");
          if (size == 1 || (rbf && size == 2)) {
            EXPECT_EQ(flips, 0) << size << " mm";
          }
          if (!setup.flip_free && rbf && size == 2) {
            // Measured: 0 on iosseg-066-lower; 9 on t3ds-013H18FF-upper (3 pairs in each of three moves of
            // 14 and 15, 2 mm extrusion / intrusion / combination).
            EXPECT_LE(intersections, 9);
          }
          if (!setup.flip_free && rbf && size == 3) {
            // Measured 21 (t3ds, 8 moves) / 33 (iosseg, 12 moves).
            EXPECT_LE(free_flips, id == "t3ds-013H18FF-upper" ? 21 : 33);
          }
          EXPECT_LT(flips / scenarios, 0.0005 * gum_faces) << size << " mm";
          EXPECT_LT(p99, setup.flip_free ? 16.0 : 25.0)
              << size << " mm";  // measured 12.9-15.3° / 20.0° at 3 mm
        }
      }
    }
  }
}

// Real scans, several teeth at once in the flip-free set-up: every tooth the same clinical move (full size:
// 3 mm / 20°), or every second tooth (both parities) with its neighbours still. In every such arrangement
// where no two crowns (as cut, moved) cross, no gum face flips and no gum face intersects another. Neighbours
// moving in opposite directions (6 mm / 40° between them) are printed, not asserted: they fold 1-11 faces in
// 8 of their 11 collision-free moves (docs/gum.md).
TEST(MorphQuality, RealScansWholeArchCombinationsKeepTheGumValidInTheFlipFreeSetup) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : {std::string("t3ds-013H18FF-upper"), std::string("iosseg-066-lower")}) {
    SCOPED_TRACE(id);
    test::Scan s = test::load_scan(id);
    const ArchParts cut = extract_parts(s.mesh, s.labels);
    const ArchParts parts = widen_papillae(s.mesh, cut, 3.5);
    ASSERT_EQ(untangle_gum(s.mesh, parts).intersections_after, 0);
    const ArchFrames frames = tooth_frames(s.mesh, parts);
    std::vector<Bvh> crowns;
    for (const ToothPart& tooth : cut.teeth) crowns.emplace_back(tooth.crown);
    RbfMorphOptions o;
    o.border_follow_distance = 6.0;
    const GumMorph morph(s.mesh, parts, rbf_gum_weights(s.mesh, parts, o));
    std::vector<Vec3> out(s.mesh.positions.size());
    int checked = 0;
    for (const char* mode : {"same", "even", "odd", "alternating"}) {
      for (const test::LocalMove& m : test::clinical_moves()) {
        SCOPED_TRACE(std::string(mode) + " " + m.name);
        std::vector<Eigen::Isometry3d> motions;
        for (size_t t = 0; t < parts.teeth.size(); ++t) {
          test::LocalMove mt = m;
          const bool odd = t % 2 == 1;
          const std::string_view md(mode);
          if ((md == "even" && odd) || (md == "odd" && !odd)) mt.shift.setZero(), mt.turn.setZero();
          if (md == "alternating" && odd) mt.shift = -mt.shift, mt.turn = -mt.turn;
          motions.push_back(test::to_motion(frames.teeth[t], mt));
        }
        bool collision = false;
        for (size_t a = 0; a < crowns.size() && !collision; ++a) {
          for (size_t b = a + 1; b < crowns.size() && !collision; ++b) {
            collision = overlap(crowns[a], Pose{motions[a].linear(), motions[a].translation()}, crowns[b],
                                Pose{motions[b].linear(), motions[b].translation()})
                            .overlapping;
          }
        }
        if (collision) continue;
        ASSERT_TRUE(morph.apply(motions, out));
        EXPECT_LT(test::seam_error(s.mesh, parts, motions, out), 1e-9);
        const MorphQuality q = morph_quality(s.mesh, parts, out);
        const int pairs = test::gum_self_intersections(s.mesh, parts, out);
        if (std::string_view(mode) == "alternating") {
          std::printf("%s alternating %s: flips %d, gum self-intersections %d\n", id.c_str(), m.name.c_str(),
                      q.flipped_faces, pairs);
          continue;
        }
        EXPECT_EQ(q.flipped_faces, 0);
        EXPECT_EQ(pairs, 0);
        EXPECT_LT(q.p99_dihedral_change_deg, 25.0);  // measured up to 23.7° (every second tooth intruded)
        ++checked;
      }
    }
    EXPECT_GE(checked, 8);  // collision-free arrangements checked: measured 8 (t3ds) / 12 (iosseg)
  }
}

// The sample table of docs/gum.md ("Flip-free"): every 20th scan of ../shared/data/scans that is not an alsh
// scan (those need welding first), single-tooth clinical moves at 3 mm / 20°, RBF, for papilla widths 2 /
// 2.5 / 3 / 3.5 mm with the border fixed or following within 6 mm. Prints collision-free flips and gum
// self-intersections, the share of crown faces handed to the gum and the largest deviation of a handed-over
// crown vertex from its tooth's rigid motion. DISABLED: a measurement, not a property (about 10 minutes of
// CPU); run with --gtest_also_run_disabled_tests --gtest_filter='MorphQuality.DISABLED_SampleScans*'.
TEST(MorphQuality, DISABLED_SampleScansFlipsBySetup) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  std::vector<std::string> ids;
  for (const auto& entry : std::filesystem::directory_iterator(test::scans_dir())) {
    if (entry.path().extension() == ".ply") ids.push_back(entry.path().stem().string());
  }
  std::sort(ids.begin(), ids.end());
  for (size_t k = 0; k < ids.size(); k += 20) {
    const std::string& id = ids[k];
    if (id.rfind("alsh", 0) == 0) continue;
    const test::Scan scan = test::load_scan(id);
    const ArchParts cut = extract_parts(scan.mesh, scan.labels);
    std::vector<Bvh> crowns;
    for (const ToothPart& tooth : cut.teeth) crowns.emplace_back(tooth.crown);
    double crown_faces = 0;
    for (int l : cut.face_label) crown_faces += l != 0;
    for (const double width : {2.0, 2.5, 3.0, 3.5}) {
      for (const double follow : {0.0, 6.0}) {
        Mesh mesh = scan.mesh;
        const ArchParts parts = widen_papillae(mesh, cut, width);
        untangle_gum(mesh, parts);
        const ArchFrames frames = tooth_frames(mesh, parts);
        RbfMorphOptions o;
        o.border_follow_distance = follow;
        const GumMorph morph(mesh, parts, rbf_gum_weights(mesh, parts, o));
        std::vector<Vec3> out(mesh.positions.size());
        int flips = 0, pairs = 0;
        double deviation = 0, handed = 0;
        for (size_t f = 0; f < cut.face_label.size(); ++f) handed += cut.face_label[f] != parts.face_label[f];
        for (size_t t = 0; t < parts.teeth.size(); ++t) {
          for (const test::LocalMove& m : test::clinical_moves()) {
            std::vector<Eigen::Isometry3d> motions(parts.teeth.size(), Eigen::Isometry3d::Identity());
            motions[t] = test::to_motion(frames.teeth[t], m);
            if (moved_crown_collides(crowns, t, motions[t])) continue;
            ASSERT_TRUE(morph.apply(motions, out));
            flips += morph_quality(mesh, parts, out).flipped_faces;
            pairs += test::gum_self_intersections(mesh, parts, out);
            for (size_t v = 0; v < out.size(); ++v) {
              if (cut.vertex_tooth[v] != static_cast<int>(t) || parts.vertex_tooth[v] >= 0) continue;
              deviation = std::max(deviation, (out[v] - motions[t] * mesh.positions[v]).norm());
            }
          }
        }
        std::printf(
            "%s papillae %.1f mm, border %s: collision-free flips %d, gum self-intersections %d; crown "
            "faces handed %.1f %%, crown deviation %.2f mm\n",
            id.c_str(), width, follow > 0 ? "follows within 6 mm" : "fixed", flips, pairs,
            100.0 * handed / crown_faces, deviation);
      }
    }
  }
}

}  // namespace
}  // namespace orthoset
