#include "orthoset/segmentation/boundary_smoothing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/tooth_segmenter.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

int top_vertex(const Mesh& m) {
  int best = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.positions[static_cast<size_t>(v)].z() > m.positions[static_cast<size_t>(best)].z()) best = v;
  return best;
}

TEST(OutlineReport, CapAnnulusAndSpur) {
  const Mesh m = test::icosphere(4, 10.0);
  const MeshTopology topo(m);
  std::vector<int> labels(m.positions.size(), 0);
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = m.positions[v].z() > 5.0 ? 1 : 0;
  OutlineReport r = outline_report(m, topo, labels, 1);
  EXPECT_TRUE(r.clean());
  EXPECT_EQ(r.loops, 1);
  EXPECT_GT(r.length, 10);
  // A ring (2 < z < 6) has two outline loops.
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = std::abs(m.positions[v].z() - 4.0) < 2.0 ? 1 : 0;
  r = outline_report(m, topo, labels, 1);
  EXPECT_EQ(r.loops, 2);
  EXPECT_FALSE(r.clean());
  // A one-vertex spike out of the cap is a spur.
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = m.positions[v].z() > 5.0 ? 1 : 0;
  int spike = -1;
  for (int v = 0; v < m.num_vertices() && spike < 0; ++v) {
    if (labels[static_cast<size_t>(v)] != 0) continue;
    int in = 0;
    for (int w : topo.vertex_neighbors(v)) in += labels[static_cast<size_t>(w)] == 1;
    if (in == 1) spike = v;
  }
  if (spike < 0)  // no vertex touches the cap by one edge only: take any vertex next to it
    for (int v = 0; v < m.num_vertices() && spike < 0; ++v)
      for (int w : topo.vertex_neighbors(v))
        if (labels[static_cast<size_t>(v)] == 0 && labels[static_cast<size_t>(w)] == 1) spike = v;
  ASSERT_GE(spike, 0);
  // A gum vertex joined to the cap: if it hangs on by one edge (no face of the cap's label), it is a spur.
  labels[static_cast<size_t>(spike)] = 1;
  r = outline_report(m, topo, labels, 1);
  int in = 0;
  for (int w : topo.vertex_neighbors(spike)) in += labels[static_cast<size_t>(w)] == 1;
  if (in == 1) {
    EXPECT_EQ(r.spurs, 1);
    EXPECT_FALSE(r.clean());
  }
}

// The cut puts a jagged outline onto the groove (a concave ring) next to it, as one clean loop.
TEST(SmoothOutlines, MovesAJaggedOutlineOntoTheGroove) {
  const Mesh m = test::icosphere(5, 10.0);  // ~0.5 mm edges
  const MeshTopology topo(m);
  const double groove_z = 5.0;
  std::vector<double> barrier(m.positions.size(), 0.0);
  for (size_t v = 0; v < barrier.size(); ++v)
    barrier[v] = std::abs(m.positions[v].z() - groove_z) < 0.35 ? 1.5 : 0.0;
  // Jagged outline: z > groove +- 0.9 mm depending on the angle.
  std::vector<int> labels(m.positions.size(), 0);
  for (size_t v = 0; v < labels.size(); ++v) {
    const Vec3& p = m.positions[v];
    const double wobble = 0.9 * std::sin(7.0 * std::atan2(p.y(), p.x()));
    labels[v] = p.z() > groove_z + wobble ? 1 : 0;
  }
  const std::vector<Seed> seeds{{top_vertex(m), 1}};
  smooth_outlines(m, topo, barrier, seeds, labels);
  int wrong = 0, far_wrong = 0;
  for (size_t v = 0; v < labels.size(); ++v) {
    const double z = m.positions[v].z();
    const bool want = z > groove_z;
    if ((labels[v] == 1) != want) {
      ++wrong;
      if (std::abs(z - groove_z) > 0.6) ++far_wrong;
    }
  }
  EXPECT_EQ(far_wrong, 0);  // every vertex off the groove's two rings is on its side
  const OutlineReport r = outline_report(m, topo, labels, 1);
  EXPECT_TRUE(r.clean()) << r.pieces << " " << r.loops << " " << r.pinches << " " << r.spurs;
}

// A sharp groove (its deepest line at 2.6 /mm, falling off more slowly on the gum side, like a 100k-vertex
// synthetic arch's 1.7-2 /mm rings): with the plain cost the whole groove sits at the cap (2 /mm) and costs
// cut_floor, so the cut is the shortest loop and gives the tooth its gum side; shifted by the groove's
// excess over cut_sharp_groove, the cut runs on the crown side of the deepest line (seg9a). A groove under
// cut_sharp_groove (the real scans': 0.7-1 /mm) is cut exactly as without the rule.
TEST(SmoothOutlines, CutsASharpGrooveOnTheCrownSideOfItsDeepestLine) {
  const Mesh m = test::icosphere(6, 10.0);  // ~0.16 mm edges
  const MeshTopology topo(m);
  const double groove_z = 5.0;
  auto groove = [&](double scale) {
    std::vector<double> barrier(m.positions.size(), 0.0);
    for (size_t v = 0; v < barrier.size(); ++v) {
      const double d = m.positions[v].z() - groove_z;  // + toward the crown
      barrier[v] = scale * std::max(0.0, 2.6 - (d > 0 ? 3.0 : 2.0) * std::abs(d));
    }
    return barrier;
  };
  std::vector<int> start(m.positions.size(), 0);
  for (size_t v = 0; v < start.size(); ++v) start[v] = m.positions[v].z() > groove_z - 0.3 ? 1 : 0;
  const std::vector<Seed> seeds{{top_vertex(m), 1}};
  SmoothingOptions plain;
  plain.cut_sharp_groove = 0;
  auto gum_side_given_to_tooth = [&](const std::vector<int>& labels) {
    int n = 0;
    for (size_t v = 0; v < labels.size(); ++v) n += m.positions[v].z() < groove_z && labels[v] == 1;
    return n;
  };
  std::vector<int> sharp = start, sharp_plain = start;
  const std::vector<double> barrier = groove(1.0);
  smooth_outlines(m, topo, barrier, seeds, sharp);
  smooth_outlines(m, topo, barrier, seeds, sharp_plain, plain);
  EXPECT_GT(gum_side_given_to_tooth(sharp_plain), 100);
  EXPECT_EQ(gum_side_given_to_tooth(sharp), 0);
  int crown_lost = 0;  // the crown side stays
  for (size_t v = 0; v < sharp.size(); ++v)
    crown_lost += m.positions[v].z() > groove_z + 0.15 && sharp[v] != 1;
  EXPECT_EQ(crown_lost, 0);
  EXPECT_TRUE(outline_report(m, topo, sharp, 1).clean());
  std::vector<int> mild = start, mild_plain = start;
  const std::vector<double> mild_barrier = groove(0.38);  // at most 0.99 /mm
  smooth_outlines(m, topo, mild_barrier, seeds, mild);
  smooth_outlines(m, topo, mild_barrier, seeds, mild_plain, plain);
  EXPECT_EQ(mild, mild_plain);
}

// A concave fissure ring inside a tooth, cheaper than its flat outline: the plain cut moves the outline
// onto the fissure and gives the band between them away (an upper molar's lingual cusp given to the
// gingiva along its central fissure); with cut_keep_radius every tooth vertex within that distance of the
// seed given as `keep` stays the tooth's (a seed not given as `keep` is cut as without the radius).
TEST(SmoothOutlines, KeepsATeethsVerticesNearItsSeed) {
  const Mesh m = test::icosphere(5, 10.0);  // ~0.5 mm edges
  const MeshTopology topo(m);
  std::vector<double> barrier(m.positions.size(), 0.0);
  for (size_t v = 0; v < barrier.size(); ++v)
    barrier[v] = std::abs(m.positions[v].z() - 6.0) < 0.35 ? 1.5 : 0.0;
  std::vector<int> start(m.positions.size(), 0);
  for (size_t v = 0; v < start.size(); ++v) start[v] = m.positions[v].z() > 5.0 ? 1 : 0;
  const int seed = top_vertex(m);
  const std::vector<Seed> seeds{{seed, 1}};
  const Vec3 at = m.positions[static_cast<size_t>(seed)];
  SmoothingOptions keep;
  keep.cut_keep_radius = 9.6;  // reaches z = 5.4 on the sphere
  auto lost = [&](const std::vector<int>& labels, double within) {
    int n = 0;
    for (size_t v = 0; v < labels.size(); ++v)
      n += start[v] == 1 && labels[v] != 1 && (m.positions[v] - at).norm() < within;
    return n;
  };
  std::vector<int> plain = start, kept = start, not_kept = start;
  smooth_outlines(m, topo, barrier, seeds, plain);
  smooth_outlines(m, topo, barrier, seeds, kept, keep, {}, {}, seeds);
  smooth_outlines(m, topo, barrier, seeds, not_kept, keep);
  EXPECT_GT(lost(plain, keep.cut_keep_radius), 100);  // the plain cut runs on the fissure
  EXPECT_EQ(lost(kept, keep.cut_keep_radius), 0);
  EXPECT_TRUE(outline_report(m, topo, kept, 1).clean());
  EXPECT_EQ(not_kept, plain);
}

// On a fine mesh the cut weighs the concavity it is given (cut_concavity's one-ring fit) instead of the
// barrier, whose 0.5 mm fit blurs the groove over several rings and whose thinned-boundary wall may lie on
// the gum side of the deepest line (on the 100k-vertex synthetic arches it does at 74 % of the line
// vertices given to a crown; seg10a): with its own concavity the outline moves onto the deepest line's
// crown side, with the barrier alone it stays on the wall. Paint stays a wall either way.
TEST(SmoothOutlines, FollowsItsOwnConcavityNotTheThinnedBoundaryOnAFineMesh) {
  const Mesh m = test::icosphere(6, 10.0);  // ~0.16 mm edges
  const MeshTopology topo(m);
  const double groove_z = 5.0, wall_z = groove_z - 0.3;
  std::vector<double> fine(m.positions.size()), barrier(m.positions.size()), painted(m.positions.size());
  for (size_t v = 0; v < fine.size(); ++v) {
    const double d = m.positions[v].z() - groove_z;  // + toward the crown
    fine[v] = std::max(0.0, 2.6 - (d > 0 ? 3.0 : 2.0) * std::abs(d));
    const double dw = m.positions[v].z() - wall_z;
    barrier[v] = std::max(0.0, 2.0 - 1.2 * std::abs(dw));  // blurred, its peak on the gum side
    painted[v] = barrier[v];
    if (std::abs(dw) < 0.08) {
      barrier[v] += GrowingOptions{}.wall;
      painted[v] = GrowingOptions{}.painted_wall;
    }
  }
  std::vector<int> start(m.positions.size(), 0);
  for (size_t v = 0; v < start.size(); ++v) start[v] = m.positions[v].z() > wall_z ? 1 : 0;
  const std::vector<Seed> seeds{{top_vertex(m), 1}};
  auto gum_side_given_to_tooth = [&](const std::vector<int>& labels) {
    int n = 0;
    for (size_t v = 0; v < labels.size(); ++v) n += m.positions[v].z() < groove_z && labels[v] == 1;
    return n;
  };
  std::vector<int> own = start, plain = start, paint = start;
  smooth_outlines(m, topo, barrier, seeds, own, {}, {}, fine);
  smooth_outlines(m, topo, barrier, seeds, plain);
  smooth_outlines(m, topo, painted, seeds, paint, {}, {}, fine);
  EXPECT_EQ(gum_side_given_to_tooth(own), 0);
  int crown_lost = 0;
  for (size_t v = 0; v < own.size(); ++v) crown_lost += m.positions[v].z() > groove_z + 0.15 && own[v] != 1;
  EXPECT_EQ(crown_lost, 0);
  EXPECT_TRUE(outline_report(m, topo, own, 1).clean());
  EXPECT_GT(gum_side_given_to_tooth(plain), 100);
  EXPECT_GT(gum_side_given_to_tooth(paint), 100);
}

// cut_concavity: the one-ring concavity (1/mm) on a mesh whose median edge is under cut_fine_below, none on
// a coarser one (the labelled real scans' median edges are 0.61-1.12 mm: those over 0.75 mm keep the
// barrier; seg15a moved the threshold from 0.4 mm, so a 20k-vertex synthetic arch's 0.63 mm edges and
// those of 9 real scans get the fine cut). Inside a sphere of radius 10 mm (faces turned inward) the
// concavity is 1/10 mm everywhere.
TEST(SmoothOutlines, HasAConcavityOfItsOwnOnlyOnAFineMesh) {
  for (const int subdivisions : {3, 4, 6}) {  // ~1.3 mm, ~0.65 mm and ~0.16 mm edges
    Mesh m = test::icosphere(subdivisions, 10.0);
    for (auto& f : m.faces) std::swap(f[1], f[2]);
    EXPECT_EQ(SmoothingOptions{}.cut_fine_below, 0.75);  // seg15a (0.4 since round 12, seg12a)
    const std::vector<double> c = cut_concavity(m);
    if (subdivisions == 3) {
      EXPECT_TRUE(c.empty());
      continue;
    }
    ASSERT_EQ(c.size(), m.positions.size());
    for (const double x : c) EXPECT_NEAR(x, 0.1, 0.01);
    SmoothingOptions never;
    never.cut_fine_below = 0;
    EXPECT_TRUE(cut_concavity(m, never).empty());
  }
}

// The cut's band spans at least cut_band mm on a fine mesh and cut_rings rings on a coarse one (cut_band is
// 2 mm by default, used where the narrow cut reaches its edge: see its comment).
TEST(SmoothOutlines, BandSpansTheSameWidthInMillimetresOnAFineMesh) {
  SmoothingOptions o;
  o.cut_band = 2.0;
  EXPECT_EQ(SmoothingOptions{}.cut_band, 2.0);
  for (const int subdivisions : {4, 6}) {
    const Mesh m = test::icosphere(subdivisions, 10.0);  // ~0.65 mm and ~0.16 mm edges
    const MeshTopology topo(m);
    std::vector<int> outline;
    for (int v = 0; v < m.num_vertices(); ++v)
      if (std::abs(m.positions[static_cast<size_t>(v)].z() - 5.0) < 0.3) outline.push_back(v);
    double length = 0;
    int edges = 0;
    for (int v : outline)
      for (int w : topo.vertex_neighbors(v)) {
        length += (m.positions[static_cast<size_t>(v)] - m.positions[static_cast<size_t>(w)]).norm();
        ++edges;
      }
    const double edge = length / edges;
    const int rings = cut_band_rings(m, outline, topo, o);
    EXPECT_GE(rings, o.cut_rings);
    EXPECT_GE(rings * edge, o.cut_band) << subdivisions;
    if (rings > o.cut_rings) {
      EXPECT_LT((rings - 1) * edge, o.cut_band) << subdivisions;  // no wider than needed
    }
    if (subdivisions == 4) {
      EXPECT_EQ(rings, o.cut_rings);  // coarse: 4 rings already span 2.6 mm
    } else {
      EXPECT_GT(rings, o.cut_rings);
    }
    SmoothingOptions rings_only = o;
    rings_only.cut_band = 0;
    EXPECT_EQ(cut_band_rings(m, outline, topo, rings_only), o.cut_rings);
  }
}

// A 10 mm sphere (0.16 mm edges) with a groove ring at height `groove_z` and a tooth flooded 1.6 mm past it:
// the set-up of the two flood-cutting tests below.
struct FloodedCap {
  explicit FloodedCap(double groove) : m(test::icosphere(6, 10.0)), topo(m), groove_z(groove) {
    barrier.assign(m.positions.size(), 0.0);
    flooded.assign(m.positions.size(), 0);
    for (size_t v = 0; v < m.positions.size(); ++v) {
      barrier[v] = std::abs(m.positions[v].z() - groove_z) < 0.2 ? 1.5 : 0.0;
      flooded[v] = m.positions[v].z() > groove_z - 1.6 ? 1 : 0;
    }
    seeds = {{top_vertex(m), 1}};
  }
  /// Vertices on the wrong side of the groove, more than 0.3 mm from it.
  int far_wrong(const std::vector<int>& labels) const {
    int n = 0;
    for (size_t v = 0; v < labels.size(); ++v) {
      const double z = m.positions[v].z();
      n += (labels[v] == 1) != (z > groove_z) && std::abs(z - groove_z) > 0.3;
    }
    return n;
  }
  Mesh m;
  MeshTopology topo;
  double groove_z;
  std::vector<double> barrier;
  std::vector<int> flooded;
  std::vector<Seed> seeds;
};

// On a fine mesh (0.16 mm edges) an outline 1.6 mm off its groove (a flood of ten rings) reaches the groove
// with the band in millimetres (cut_band = 2, the default); with cut_rings alone (4 rings, 0.65 mm a pass)
// it stays short of it, and so does an incremental cut (with a region), which cuts on cut_rings (seg8a).
// An outline near its groove is cut the same with the band as without it (seg8a).
TEST(SmoothOutlines, TrimsAFloodOfManyRingsOnAFineMesh) {
  const FloodedCap cap(5.0);
  const auto& [m, topo, groove_z, barrier, flooded, seeds] = cap;
  auto far_wrong = [&](const std::vector<int>& labels) { return cap.far_wrong(labels); };
  std::vector<int> labels = flooded;
  smooth_outlines(m, topo, barrier, seeds, labels);
  EXPECT_EQ(far_wrong(labels), 0);
  EXPECT_TRUE(outline_report(m, topo, labels, 1).clean());
  SmoothingOptions rings_only;
  rings_only.cut_band = 0;
  labels = flooded;
  smooth_outlines(m, topo, barrier, seeds, labels, rings_only);
  EXPECT_GT(far_wrong(labels), 100);
  std::vector<int> everywhere(m.positions.size());
  for (size_t v = 0; v < everywhere.size(); ++v) everywhere[v] = static_cast<int>(v);
  labels = flooded;
  smooth_outlines(m, topo, barrier, seeds, labels, {}, everywhere);
  EXPECT_GT(far_wrong(labels), 100);
  // The wide band is only used where the cut on cut_rings reaches its edge: an outline two rings off its
  // groove is cut to the same labels with the band as without it.
  std::vector<int> near(m.positions.size(), 0);
  for (size_t v = 0; v < near.size(); ++v) near[v] = m.positions[v].z() > groove_z - 0.3 ? 1 : 0;
  std::vector<int> with_band = near, without = near;
  smooth_outlines(m, topo, barrier, seeds, with_band);
  smooth_outlines(m, topo, barrier, seeds, without, rings_only);
  EXPECT_NE(with_band, near);     // the cut moved the outline...
  EXPECT_EQ(with_band, without);  // ...to the same place with the band
}

// The cut gives a tooth's flood up only where it keeps cut_min_kept of the tooth: a cap 3 mm high on a 10 mm
// sphere flooded 1.6 mm past its groove keeps 0.65 of its vertices when cut back. Automatic mode's 0.7
// leaves the flood; seeded mode's 0.6 (SegmentationOptions::centred_seed_min_kept, with_centred_seeds)
// cuts it back (seg19c: 20k closed upper arches' lateral incisors).
TEST(SmoothOutlines, SeededModeCutsBackAFloodOfAThirdOfTheTooth) {
  const FloodedCap fc(7.0);
  const auto& [m, topo, groove_z, barrier, flooded, seeds] = fc;
  int cap = 0, tooth = 0;
  for (size_t v = 0; v < flooded.size(); ++v) {
    tooth += flooded[v];
    cap += m.positions[v].z() > groove_z ? 1 : 0;
  }
  const double kept = static_cast<double>(cap) / tooth;
  ASSERT_GT(kept, with_centred_seeds({}).smoothing.cut_min_kept);
  ASSERT_LT(kept, SmoothingOptions{}.cut_min_kept);
  auto wrong = [&](const std::vector<int>& labels) { return fc.far_wrong(labels); };
  std::vector<int> labels = flooded;
  smooth_outlines(m, topo, barrier, seeds, labels);
  EXPECT_GT(wrong(labels), 100);
  labels = flooded;
  smooth_outlines(m, topo, barrier, seeds, labels, with_centred_seeds({}).smoothing);
  EXPECT_EQ(wrong(labels), 0);
  EXPECT_TRUE(outline_report(m, topo, labels, 1).clean());
}

// Tidying removes spurs and pinches and leaves a clean cap alone.
TEST(TidyOutlines, RemovesSpursAndKeepsCleanOutlines) {
  const Mesh m = test::icosphere(4, 10.0);
  const MeshTopology topo(m);
  std::vector<int> labels(m.positions.size(), 0);
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = m.positions[v].z() > 5.0 ? 1 : 0;
  const std::vector<Seed> seeds{{top_vertex(m), 1}};
  std::vector<int> tidy = labels;
  EXPECT_EQ(tidy_outlines(m, topo, seeds, tidy), 0);
  EXPECT_EQ(tidy, labels);
  // Spikes: gum vertices next to the cap that touch it by one or two edges become tooth.
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (labels[static_cast<size_t>(v)] != 0) continue;
    int in = 0;
    for (int w : topo.vertex_neighbors(v)) in += labels[static_cast<size_t>(w)] == 1;
    if (in == 1) tidy[static_cast<size_t>(v)] = 1;
  }
  tidy_outlines(m, topo, seeds, tidy);
  const OutlineReport r = outline_report(m, topo, tidy, 1);
  EXPECT_EQ(r.spurs, 0);
  EXPECT_EQ(r.pinches, 0);
  EXPECT_EQ(r.pieces, 1);
}

struct Scan {
  Mesh mesh;
  LabelSet gt;
  std::vector<ToothSeed> seeds;
};

Scan load(const std::string& id) {
  Scan s{
      read_mesh(test::scans_dir() / (id + ".ply")), read_label_set(test::scans_dir() / (id + ".json")), {}};
  for (const auto& c : central_vertices(s.mesh, MeshTopology(s.mesh), s.gt.labels))
    s.seeds.push_back({c.vertex, c.label});
  return s;
}

// Every tooth outline of a seeded segmentation of real scans (manifold, no handles) is one clean loop.
TEST(SmoothOutlines, EveryToothOutlineIsOneCleanLoopOnRealScans) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-065-lower", "t3ds-013H18FF-upper", "iosseg-011-upper"}) {
    const Scan s = load(id);
    ToothSegmenter seg(s.mesh, with_centred_seeds({}));
    seg.set_seeds(s.seeds);
    std::set<int> teeth(seg.labels().begin(), seg.labels().end());
    teeth.erase(0);
    EXPECT_EQ(teeth.size(), s.seeds.size()) << id;
    for (int t : teeth) {
      const OutlineReport r = outline_report(seg.mesh(), seg.topology(), seg.labels(), t);
      EXPECT_TRUE(r.clean()) << id << " tooth " << t << ": pieces " << r.pieces << " loops " << r.loops
                             << " pinches " << r.pinches << " spurs " << r.spurs;
    }
  }
}

// Seeded mode's cut keeps the crowns its flood had (seg13d): on these two scans the cut without
// cut_keep_radius gave half of a third molar to the gingiva (iosseg-085-lower 48: 128 of its 288 labelled
// vertices kept; iosseg-008-upper 18: 67 of 132).
TEST(SmoothOutlines, SeededCutKeepsTheCrownsTheFloodHadOnRealScans) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] : {std::pair{"iosseg-085-lower", 48}, std::pair{"iosseg-008-upper", 18}}) {
    const Scan s = load(id);
    auto kept_share = [&](double keep_radius, double* scan_iou) {
      SegmentationOptions o = with_centred_seeds({});
      if (keep_radius >= 0) o.smoothing.cut_keep_radius = keep_radius;
      // The keep radius on the flood it was made for: the crown centres (round 17) give iosseg-008-upper
      // 18 a centred origin, which keeps 0.75 of it even without the keep.
      o.crown_centres = false;
      ToothSegmenter seg(s.mesh, o);
      seg.set_seeds(s.seeds);
      int gt = 0, own = 0;
      for (size_t v = 0; v < s.gt.labels.size(); ++v)
        if (s.gt.labels[v] == fdi) ++gt, own += seg.labels()[v] == fdi;
      LabelSet pred;
      pred.labels = seg.labels();
      *scan_iou = score_segmentation(s.gt, pred).tooth_iou_all;
      return static_cast<double>(own) / gt;
    };
    double with_keep = 0, without = 0;
    EXPECT_GE(kept_share(-1, &with_keep), 0.85) << id << " " << fdi;
    EXPECT_LT(kept_share(0, &without), 0.6) << id << " " << fdi;
    EXPECT_GT(with_keep, without) << id;  // the scan as a whole gains too
  }
}

// With the exact flood and no outline post-processing, an incremental seed move or paint stroke gives
// exactly the labels of a full run (the flood's widening makes it so even where the change reaches the
// neighbouring teeth).
TEST(ToothSegmenterIncremental, ExactFloodEqualsAFullRun) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  SegmentationOptions o = with_centred_seeds({});
  o.exact_flood = true;
  o.smoothing.band_rings = 0;
  o.smoothing.iterations = 0;
  o.smoothing.cut_rings = 0;
  o.smoothing.tidy = false;
  for (const std::string id : {"t3ds-013H18FF-upper", "iosseg-011-upper"}) {
    const Scan s = load(id);
    ToothSegmenter seg(s.mesh, o);
    seg.set_seeds(s.seeds);
    for (size_t i = 0; i < s.seeds.size(); i += 3) {
      const int v = s.seeds[i].vertex, w = seg.topology().vertex_neighbors(v)[0];
      seg.move_seed(static_cast<int>(i), w);
      auto moved = s.seeds;
      moved[i].vertex = w;
      ToothSegmenter full(s.mesh, o);
      full.set_seeds(moved);
      EXPECT_EQ(seg.labels(), full.labels()) << id << " seed " << i;
      seg.move_seed(static_cast<int>(i), v);
    }
    for (size_t i = 1; i < s.seeds.size(); i += 4) {
      const PaintStroke stroke{s.mesh.positions[static_cast<size_t>(s.seeds[i].vertex)], 2.0,
                               PaintMode::kErase};
      seg.paint(stroke);
      ToothSegmenter full(s.mesh, o);
      full.paint(stroke);
      full.set_seeds(s.seeds);
      EXPECT_EQ(seg.labels(), full.labels()) << id << " stroke " << i;
      seg.undo_paint();
    }
  }
}

}  // namespace
}  // namespace orthoset
