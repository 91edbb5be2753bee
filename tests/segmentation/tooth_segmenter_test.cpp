#include "orthoset/segmentation/tooth_segmenter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/arch_frame.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "orthoset/synth/arch_synth.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// Seeded mode's options with the exact flood and every outline step off: the labels are the flood's, so an
// incremental change must give a full run's labels (the agreement tests).
SegmentationOptions flood_only_seeded_options() {
  SegmentationOptions o = with_centred_seeds({});
  o.exact_flood = true;
  o.smoothing.band_rings = 0;
  o.smoothing.iterations = 0;
  o.smoothing.cut_rings = 0;
  o.smoothing.tidy = false;
  return o;
}

// orthoset synth's default upper arch of `seed`, welded, with one seed per tooth at its crown's most central
// vertex (as a user clicks): the set-up of the fine-arch agreement tests.
struct CentredArch {
  WeldedMesh w;
  std::vector<ToothSeed> seeds;
};
CentredArch centred_synthetic_upper_arch(std::uint64_t seed) {
  SynthOptions so;  // orthoset synth's defaults
  so.seed = seed;
  const SynthArch arch = synthesize_arch(Jaw::kUpper, so);
  CentredArch out{weld_duplicate_vertices(arch.mesh), {}};
  std::vector<int> gt(static_cast<size_t>(out.w.mesh.num_vertices()), 0);
  for (size_t v = 0; v < out.w.to_welded.size(); ++v)
    gt[static_cast<size_t>(out.w.to_welded[v])] = arch.labels.labels[v];
  for (const auto& c : central_vertices(out.w.mesh, MeshTopology(out.w.mesh), gt))
    out.seeds.push_back({c.vertex, c.label});
  return out;
}

struct Scan {
  Mesh mesh;
  LabelSet gt;
};

Scan load(const std::string& id) {
  return {read_mesh(test::scans_dir() / (id + ".ply")), read_label_set(test::scans_dir() / (id + ".json"))};
}

std::vector<ToothSeed> gt_seeds(const Scan& s) {
  std::vector<ToothSeed> out;
  for (const auto& c : central_vertices(s.mesh, MeshTopology(s.mesh), s.gt.labels))
    out.push_back({c.vertex, c.label});
  return out;
}

double tooth_iou(const std::vector<int>& pred, const LabelSet& gt) {
  LabelSet p;
  p.labels = pred;
  return score_segmentation(gt, p).tooth_iou_all;
}

// The IoU of tooth `fdi` between the predicted labels and the ground truth (0 where neither has it).
double fdi_iou(const std::vector<int>& pred, const LabelSet& gt, int fdi) {
  int both = 0, either = 0;
  for (size_t v = 0; v < pred.size(); ++v) {
    both += pred[v] == fdi && gt.labels[v] == fdi;
    either += pred[v] == fdi || gt.labels[v] == fdi;
  }
  return either > 0 ? static_cast<double>(both) / either : 0.0;
}

// Seeded mode on real scans of two datasets: every tooth found, and the measured quality holds.
TEST(ToothSegmenter, SeededModeOnRealScans) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-065-lower", "t3ds-013H18FF-upper"}) {
    const Scan s = load(id);
    ToothSegmenter seg(s.mesh, with_centred_seeds({}));
    seg.set_seeds(gt_seeds(s));
    LabelSet p;
    p.labels = seg.labels();
    const auto r = score_segmentation(s.gt, p);
    EXPECT_EQ(r.missed, 0) << id;
    EXPECT_GT(r.tooth_iou, 0.83) << id;  // measured 0.845 (t3ds) and 0.941 (iosseg)
    EXPECT_EQ(r.id_rate, 1.0) << id;
  }
}

// set_clicked_seeds switches a segmenter built with automatic mode's options to seeded mode's
// (with_centred_seeds): the labels equal a segmenter built with them. A seed's free cap (ToothSeed::free_cap)
// beyond its free radius changes nothing, and it stays a user's seed (crown shape, the cut's keep radius),
// while a cap under it keeps the free disk smaller, as a free radius of the seed's own would.
TEST(ToothSegmenter, ClickedSeedsRunWithSeededModesOptions) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Scan s = load("iosseg-065-lower");
  ToothSegmenter seeded(s.mesh, with_centred_seeds({}));
  seeded.set_seeds(gt_seeds(s));
  ToothSegmenter clicked(s.mesh);
  EXPECT_FALSE(clicked.options().crown_shaped_seeds);
  std::vector<ToothSeed> capped = gt_seeds(s);
  for (ToothSeed& t : capped) t.free_cap = 50.0;
  clicked.set_clicked_seeds(capped);
  EXPECT_TRUE(clicked.options().crown_shaped_seeds);
  EXPECT_EQ(clicked.labels(), seeded.labels());
  for (ToothSeed& t : capped) t.free_cap = 0.0;
  clicked.set_seeds(capped);
  EXPECT_NE(clicked.labels(), seeded.labels());
}

// Seeded mode's crown shapes (crown_shape.hpp): on iosseg-098-upper the seeds of 14, 15 and 25 sit on the
// palatal cusp, and with round limits the buccal cusp went to the gum (IoU 0.40-0.50, 3 of the corpus'
// 44 seeded misses; measured with the shapes 0.95-0.97).
TEST(ToothSegmenter, CrownShapedSeedsKeepBothCuspsOfUpperPremolars) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Scan s = load("iosseg-098-upper");
  auto segment = [&](bool shaped) {
    SegmentationOptions o = with_centred_seeds({});
    EXPECT_TRUE(o.crown_shaped_seeds);
    o.crown_shaped_seeds = shaped;
    ToothSegmenter seg(s.mesh, o);
    seg.set_seeds(gt_seeds(s));
    return seg.labels();
  };
  const std::vector<int> round = segment(false), shaped = segment(true);
  for (int fdi : {14, 15, 25}) {
    EXPECT_LT(fdi_iou(round, s.gt, fdi), 0.55) << fdi;
    EXPECT_GT(fdi_iou(shaped, s.gt, fdi), 0.9) << fdi;
  }
  EXPECT_GT(tooth_iou(shaped, s.gt), tooth_iou(round, s.gt) + 0.1);
}

// Seeded mode's crown centres (crown_centres): the seed of an upper premolar (its labelled crown's most
// central vertex) can lie on one cusp, and the other half of the crown went to the gum or a neighbour
// (t3ds-4O6ZE6F3-upper 25 0.48, iosseg-068-upper 25 0.48, iosseg-088-upper 24 0.51: 3 of the corpus'
// seeded misses; measured with the centres 0.96, 0.86, 0.96). Since seeded mode's cut may give up 40 % of
// a tooth (SegmentationOptions::centred_seed_min_kept 0.6, seg19c) t3ds-4O6ZE6F3-upper's 25 keeps 0.61
// without the centres (0.48 before): the half-lost bound is 0.65.
TEST(ToothSegmenter, CrownCentresKeepBothHalvesOfUpperPremolars) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] : {std::pair{"t3ds-4O6ZE6F3-upper", 25}, std::pair{"iosseg-068-upper", 25},
                                std::pair{"iosseg-088-upper", 24}}) {
    const Scan s = load(id);
    auto segment = [&](bool centres) {
      SegmentationOptions o = with_centred_seeds({});
      EXPECT_TRUE(o.crown_centres);
      o.crown_centres = centres;
      ToothSegmenter seg(s.mesh, o);
      seg.set_seeds(gt_seeds(s));
      return seg.labels();
    };
    const std::vector<int> plain = segment(false), centred = segment(true);
    EXPECT_LT(fdi_iou(plain, s.gt, fdi), 0.65) << id << " " << fdi;
    EXPECT_GT(fdi_iou(centred, s.gt, fdi), 0.8) << id << " " << fdi;
    EXPECT_GT(tooth_iou(centred, s.gt), tooth_iou(plain, s.gt)) << id;
  }
}

// Seeded mode's cells (crown_cells): a lower incisor whose seed lies behind its own incisal groove was
// flooded from its neighbour across a weak contact (the whole corpus, seeded: iosseg-076-lower 31 / 43
// 0.59 / 0.71 -> 0.90 / 0.92, iosseg-046-lower 41 0.68 -> 0.92, measured; no tooth lost more than 0.02).
// Measured on the floods the cells were made for, without the crown centres: since the lower premolars have
// one (seg18e), iosseg-076-lower 43 gives 57 of its cervical vertices to the gingiva (0.95 -> 0.71) while 34
// gains (0.64 -> 0.92) and the scan's mean tooth IoU rises (+0.003).
TEST(ToothSegmenter, CellsKeepLowerIncisorsFromTheirNeighbours) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, teeth] : std::vector<std::pair<std::string, std::vector<int>>>{
           {"iosseg-076-lower", {31, 43}}, {"iosseg-046-lower", {41}}}) {
    const Scan s = load(id);
    auto segment = [&](bool cells) {
      SegmentationOptions o = with_centred_seeds({});
      EXPECT_TRUE(o.crown_cells);
      o.crown_cells = cells;
      o.crown_centres = false;
      ToothSegmenter seg(s.mesh, o);
      seg.set_seeds(gt_seeds(s));
      return seg.labels();
    };
    const std::vector<int> without = segment(false), with = segment(true);
    for (int fdi : teeth) {
      EXPECT_LT(fdi_iou(without, s.gt, fdi), 0.75) << id << " " << fdi;
      EXPECT_GT(fdi_iou(with, s.gt, fdi), 0.85) << id << " " << fdi;
    }
    EXPECT_GT(tooth_iou(with, s.gt), tooth_iou(without, s.gt)) << id;
  }
}

// Moving, adding or deleting a seed changes its neighbours' crown shapes (the line through their
// neighbours' seeds): with the exact flood and no outline post-processing the incremental result is still a
// full run's, for moves of 2 mm along the arch.
TEST(ToothSegmenterIncremental, CrownShapedSeedMovesEqualAFullRun) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  SegmentationOptions o = flood_only_seeded_options();
  const Scan s = load("iosseg-098-upper");
  const std::vector<ToothSeed> seeds = gt_seeds(s);
  ToothSegmenter seg(s.mesh, o);
  seg.set_seeds(seeds);
  auto nearest = [&](const Vec3& p) {
    int best = 0;
    for (int v = 0; v < s.mesh.num_vertices(); ++v)
      if ((s.mesh.positions[static_cast<size_t>(v)] - p).squaredNorm() <
          (s.mesh.positions[static_cast<size_t>(best)] - p).squaredNorm())
        best = v;
    return best;
  };
  int checked = 0;
  for (size_t i = 1; i + 1 < seeds.size(); i += 3) {
    const Vec3 p = s.mesh.positions[static_cast<size_t>(seeds[i].vertex)];
    const Vec3 along = (s.mesh.positions[static_cast<size_t>(seeds[i + 1].vertex)] - p).normalized();
    const int w = nearest(p + 2.0 * along);
    seg.move_seed(static_cast<int>(i), w);
    auto moved = seeds;
    moved[i].vertex = w;
    ToothSegmenter full(s.mesh, o);
    full.set_seeds(moved);
    EXPECT_EQ(seg.labels(), full.labels()) << "seed " << i;
    seg.move_seed(static_cast<int>(i), seeds[i].vertex);
    ++checked;
  }
  EXPECT_GE(checked, 4);
  // A seed deleted (a full run) and added again (incremental): both neighbours' shapes change.
  const ToothSeed again = seeds[4];
  seg.delete_seed(4);
  seg.add_seed(again.vertex, again.fdi);
  ToothSegmenter full(s.mesh, o);
  full.set_seeds(seg.seeds());
  EXPECT_EQ(seg.labels(), full.labels());
}

TEST(ToothSegmenter, CorrectionsAreIncrementalAndUndoable) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Scan s = load("iosseg-065-lower");
  ToothSegmenter seg(s.mesh);
  const auto seeds = gt_seeds(s);
  seg.set_seeds(seeds);
  const std::vector<int> base = seg.labels();
  // Move a seed to a neighbouring vertex: the incremental result equals a full run with that seed.
  const int v = seeds[3].vertex;
  const int w = seg.topology().vertex_neighbors(v)[0];
  seg.move_seed(3, w);
  auto moved = seeds;
  moved[3].vertex = w;
  ToothSegmenter full(s.mesh);
  full.set_seeds(moved);
  EXPECT_GT(tooth_iou(seg.labels(),
                      [&] {
                        LabelSet l;
                        l.labels = full.labels();
                        return l;
                      }()),
            0.99);
  seg.move_seed(3, v);
  // Paint then undo gives back the previous segmentation; the stroke is recorded.
  const std::vector<int> before = seg.labels();
  seg.paint({s.mesh.positions[static_cast<size_t>(seeds[5].vertex)], 2.0, PaintMode::kAdd});
  EXPECT_EQ(seg.strokes().size(), 1u);
  ASSERT_TRUE(seg.undo_paint());
  EXPECT_TRUE(seg.strokes().empty());
  EXPECT_GT(tooth_iou(seg.labels(),
                      [&] {
                        LabelSet l;
                        l.labels = before;
                        return l;
                      }()),
            0.99);
  // Merge two teeth into one, renumber, delete.
  const int a = seeds[0].fdi, b = seeds[1].fdi;
  seg.merge_teeth(a, b);
  EXPECT_EQ(std::count(seg.labels().begin(), seg.labels().end(), b), 0);
  seg.renumber(a, 48);
  EXPECT_EQ(std::count(seg.labels().begin(), seg.labels().end(), a), 0);
  EXPECT_GT(std::count(seg.labels().begin(), seg.labels().end(), 48), 0);
  seg.delete_tooth(48);
  EXPECT_EQ(std::count(seg.labels().begin(), seg.labels().end(), 48), 0);
  // Split a tooth grown from two seeds on it into two teeth.
  seg.set_seeds(seeds);
  const int t = seeds[6].fdi;
  std::vector<int> on_t;
  for (int u = 0; u < s.mesh.num_vertices(); ++u)
    if (seg.labels()[static_cast<size_t>(u)] == t) on_t.push_back(u);
  seg.split_tooth(t, on_t.front(), on_t.back(), 18);
  EXPECT_GT(std::count(seg.labels().begin(), seg.labels().end(), 18), 0);
  EXPECT_GT(std::count(seg.labels().begin(), seg.labels().end(), t), 0);
}

// The arch frame follows the scan when it is rotated: nothing assumes a common frame.
TEST(ArchFrame, IsEquivariantUnderRotation) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  Scan s = load("t3ds-013H18FF-upper");
  ToothSegmenter seg(s.mesh);
  const ArchFrame f0 = find_arch_frame(seg.mesh(), seg.topology(), seg.curvature());
  // Occlusal from the labels: gum centroid -> teeth centroid.
  Vec3 ct = Vec3::Zero(), cg = Vec3::Zero();
  int nt = 0, ng = 0;
  for (size_t v = 0; v < s.gt.labels.size(); ++v)
    (s.gt.labels[v] ? (ct += s.mesh.positions[v], ++nt) : (cg += s.mesh.positions[v], ++ng));
  EXPECT_GT(f0.occlusal.dot((ct / nt - cg / ng).normalized()), 0.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.1, Vec3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  Mesh rot = s.mesh;
  for (auto& p : rot.positions) p = R * p + Vec3(5, -7, 3);
  ToothSegmenter seg_r(rot);
  const ArchFrame f1 = find_arch_frame(seg_r.mesh(), seg_r.topology(), seg_r.curvature());
  EXPECT_GT(f1.occlusal.dot(R * f0.occlusal), 0.99);
  EXPECT_GT(f1.anterior.dot(R * f0.anterior), 0.95);
}

TEST(AutomaticSegmentation, FindsAndNumbersTheTeethOfARealScan) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Scan s = load("iosseg-065-lower");
  ToothSegmenter seg(s.mesh);
  const AutomaticResult r = segment_automatically(seg);
  EXPECT_EQ(r.jaw, Jaw::kLower);
  LabelSet p;
  p.labels = seg.labels();
  const auto m = score_segmentation(s.gt, p);
  EXPECT_GE(m.matched, 8);  // of 12 (measured, see docs/segmentation.md)
  EXPECT_GT(m.tooth_iou, 0.75);
}

int count_label(const std::vector<int>& labels, int t) {
  return static_cast<int>(std::count(labels.begin(), labels.end(), t));
}

// The paint tool repairs what detection missed: where a tooth flooded the gum, painting its true margin
// (small dabs along the ground-truth outline) gives the gum back, even inside the seed's free radius;
// the incremental result agrees with a full run over the same strokes.
TEST(ToothSegmenterPaint, PaintingTheTrueMarginStopsAFloodedTooth) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"t3ds-013H18FF-upper", "iosseg-011-upper", "iosseg-040-upper"}) {
    const Scan s = load(id);
    const std::vector<ToothSeed> seeds = gt_seeds(s);
    ToothSegmenter seg(s.mesh);
    seg.set_seeds(seeds);
    const std::vector<int> base = seg.labels();
    std::map<int, int> flooded;  // tooth -> its vertices that are gum in the ground truth
    for (size_t v = 0; v < base.size(); ++v)
      if (base[v] > 0 && s.gt.labels[v] == 0) ++flooded[base[v]];
    const auto worst = std::max_element(flooded.begin(), flooded.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
    ASSERT_NE(worst, flooded.end()) << id;
    const int t = worst->first;
    ASSERT_GE(worst->second, 5) << id;
    std::vector<PaintStroke> strokes;
    for (int v = 0; v < s.mesh.num_vertices(); ++v) {
      if (s.gt.labels[static_cast<size_t>(v)] != t) continue;
      bool outline = false;
      for (int w : seg.topology().vertex_neighbors(v))
        outline = outline || s.gt.labels[static_cast<size_t>(w)] != t;
      if (outline) strokes.push_back({s.mesh.positions[static_cast<size_t>(v)], 0.5, PaintMode::kAdd});
    }
    for (const PaintStroke& stroke : strokes) seg.paint(stroke);
    int flooded_after = 0;
    for (size_t v = 0; v < base.size(); ++v)
      flooded_after += seg.labels()[v] == t && s.gt.labels[v] == 0 ? 1 : 0;
    LabelSet one_tooth_gt = s.gt;
    for (int& l : one_tooth_gt.labels) l = l == t ? t : 0;
    auto iou_of_t = [&](const std::vector<int>& labels) {
      std::vector<int> only(labels.size());
      for (size_t v = 0; v < labels.size(); ++v) only[v] = labels[v] == t ? t : 0;
      return tooth_iou(only, one_tooth_gt);
    };
    EXPECT_LE(flooded_after, worst->second / 3) << id << " tooth " << t << " flooded " << worst->second;
    // The painted line itself is the tooth's outermost ring, and either side may take it: a flood of a
    // few vertices is then within that noise.
    if (worst->second >= 10)
      EXPECT_GT(iou_of_t(seg.labels()), iou_of_t(base) + 0.01) << id << " tooth " << t;
    else
      EXPECT_GT(iou_of_t(seg.labels()), iou_of_t(base) - 0.005) << id << " tooth " << t;
    ToothSegmenter full(s.mesh);
    for (const PaintStroke& stroke : strokes) full.paint(stroke);
    full.set_seeds(seeds);
    EXPECT_GT(tooth_iou(seg.labels(),
                        [&] {
                          LabelSet l;
                          l.labels = full.labels();
                          return l;
                        }()),
              0.98)  // the incremental outline clean-up is local (docs/segmentation.md): measured 0.990-1
        << id;
  }
}

// A groove drawn across a crown cuts its far part off (the gum takes it: the tooth would have to cross
// the drawn wall); erasing the same groove gives it back.
TEST(ToothSegmenterPaint, AGrooveDrawnAcrossACrownCutsItAndErasingItHealsIt) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Scan s = load("iosseg-065-lower");
  const std::vector<ToothSeed> seeds = gt_seeds(s);
  ToothSegmenter seg(s.mesh);
  seg.set_seeds(seeds);
  const std::vector<int> base = seg.labels();
  const std::vector<char> base_boundary = seg.boundary();
  int tested = 0;
  for (const ToothSeed& seed : seeds) {
    const int t = base[static_cast<size_t>(seed.vertex)];
    if (t <= 0) continue;
    const Vec3 c = s.mesh.positions[static_cast<size_t>(seed.vertex)];
    Vec3 far = c;
    for (int v = 0; v < s.mesh.num_vertices(); ++v)
      if (base[static_cast<size_t>(v)] == t &&
          (s.mesh.positions[static_cast<size_t>(v)] - c).norm() > (far - c).norm())
        far = s.mesh.positions[static_cast<size_t>(v)];
    // A groove across the crown, 60 % of the way from the seed to its farthest vertex, in the plane
    // there normal to that direction: on every edge of (or next to) the tooth that crosses the plane, a
    // small dab on the endpoint nearer to it (so no edge of the vertex graph crosses the line unpainted).
    const Vec3 dir = (far - c).normalized();
    const Vec3 mid = c + 0.6 * (far - c);
    auto side = [&](int v) { return (s.mesh.positions[static_cast<size_t>(v)] - mid).dot(dir); };
    auto near_tooth = [&](int v) {
      bool near = base[static_cast<size_t>(v)] == t;
      for (int w : seg.topology().vertex_neighbors(v)) near = near || base[static_cast<size_t>(w)] == t;
      return near && (s.mesh.positions[static_cast<size_t>(v)] - c).norm() < (far - c).norm() + 1.5;
    };
    std::vector<int> line;
    for (int v = 0; v < s.mesh.num_vertices(); ++v)
      for (int w : seg.topology().vertex_neighbors(v))
        if (side(v) <= 0 && side(w) > 0 && near_tooth(v) && near_tooth(w))
          line.push_back(-side(v) < side(w) ? v : w);
    std::sort(line.begin(), line.end());
    line.erase(std::unique(line.begin(), line.end()), line.end());
    std::vector<Vec3> centres;
    for (int v : line) centres.push_back(s.mesh.positions[static_cast<size_t>(v)]);
    // The tooth's vertices more than 1 mm beyond the groove; the test needs them next to the gum (a
    // groove that rings a cusp tip encloses it: nothing but its own tooth can reach it, and it stays).
    int beyond = 0, beyond_on_gum = 0;
    for (int v = 0; v < s.mesh.num_vertices(); ++v) {
      if (base[static_cast<size_t>(v)] != t ||
          (s.mesh.positions[static_cast<size_t>(v)] - mid).dot(dir) <= 1.0)
        continue;
      ++beyond;
      bool on_gum = false;
      for (int w : seg.topology().vertex_neighbors(v)) on_gum |= base[static_cast<size_t>(w)] == 0;
      beyond_on_gum += on_gum;
    }
    if (beyond < 5 || beyond_on_gum < 3) continue;
    for (const Vec3& p : centres) seg.paint({p, 0.05, PaintMode::kAdd});
    int beyond_cut = 0;
    for (int v = 0; v < s.mesh.num_vertices(); ++v)
      beyond_cut += seg.labels()[static_cast<size_t>(v)] == t &&
                    (s.mesh.positions[static_cast<size_t>(v)] - mid).dot(dir) > 1.0;
    const int cut = count_label(seg.labels(), t);
    // Erased again on the crown (the ends on the gum stay: erasing there would take the real groove's
    // wall away too).
    int erased = 0;
    for (size_t i = 0; i < line.size(); ++i)
      if (base[static_cast<size_t>(line[i])] == t) {
        seg.paint({centres[i], 0.05, PaintMode::kErase});
        ++erased;
      }
    const int healed = count_label(seg.labels(), t);
    const int before = count_label(base, t);
    EXPECT_EQ(beyond_cut, 0) << "tooth " << t << ": " << beyond << " vertices beyond the groove before";
    EXPECT_LT(cut, before) << "tooth " << t;
    // Healed as a full run on the same strokes heals it: the incremental cut is redone where the erasing
    // changed the barrier (measured: 11 of 12 teeth as before, one vertex more or less on the others;
    // before seg15d two lateral incisors stayed at 85-86 %, 42 at 216 of 254, where a full run gave 254).
    EXPECT_GT(healed, 0.98 * before) << "tooth " << t << " cut " << cut;
    EXPECT_LT(healed, 1.02 * before) << "tooth " << t << " cut " << cut;
    EXPECT_NEAR(healed, count_label(seg.full_run_labels(), t), 3) << "tooth " << t;
    for (size_t i = 0; i < centres.size() + static_cast<size_t>(erased); ++i) seg.undo_paint();
    EXPECT_EQ(seg.labels(), base) << "undo gives back the labels exactly";
    EXPECT_EQ(seg.boundary(), base_boundary);
    ++tested;
  }
  EXPECT_GE(tested, 8);
}

int differing(const std::vector<int>& a, const std::vector<int>& b) {
  int d = 0;
  for (size_t v = 0; v < a.size(); ++v) d += a[v] != b[v];
  return d;
}

// The vertex of `labels` label `t` next to another label nearest to `p` (an outline vertex of tooth t).
int outline_vertex_near(const ToothSegmenter& seg, int t, const Vec3& p) {
  const std::vector<int>& labels = seg.labels();
  int best = -1;
  for (int v = 0; v < seg.mesh().num_vertices(); ++v) {
    if (labels[static_cast<size_t>(v)] != t) continue;
    bool outline = false;
    for (int w : seg.topology().vertex_neighbors(v)) outline = outline || labels[static_cast<size_t>(w)] != t;
    if (outline && (best < 0 || (seg.mesh().positions[static_cast<size_t>(v)] - p).squaredNorm() <
                                    (seg.mesh().positions[static_cast<size_t>(best)] - p).squaredNorm()))
      best = v;
  }
  return best;
}

int nearest_vertex(const Mesh& mesh, const Vec3& p) {
  int best = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if ((mesh.positions[static_cast<size_t>(v)] - p).squaredNorm() <
        (mesh.positions[static_cast<size_t>(best)] - p).squaredNorm())
      best = v;
  return best;
}

// Every kind of correction, one after the other with no full run in between, against a full run on the
// same inputs (full_run_labels: the same seeds and feature boundary). With the exact flood the flood is a
// full run's; the outline steps run locally on a wider area than they keep, the cut widens where it moves
// past what it keeps, and on a fine mesh (iosseg-065-lower: median edge under cut_fine_below) the contact
// rules run there too (docs/segmentation.md, "Incremental corrections, rounds 15 (seg15d) and 16
// (seg16e)"): on every 8th scan of the corpus 95 % of random corrections then give a full run's labels
// exactly, the rest a few outline vertices (up to ~100). Here, each step from a full run's labels: at least
// three quarters of the steps exact (measured: 10, 10 and 9 of 10; with the contact rules but not the
// widening 10, 7 and 9), none more than 1.5 % of the scan off.
// On a mesh finer than ContactOptions::plane_fine_below (0.55 mm median edge: the synth default's 100k
// vertices, the 213k-face unlabelled scan) a full run repeats the plane rule until it is stable
// (settle_contacts_until_stable); incremental updates run the same function on the area they keep.
TEST(ToothSegmenterIncremental, CorrectionsAgreeWithAFullRunWhereThePlaneRuleRepeats) {
  auto [w, seeds] = centred_synthetic_upper_arch(3);
  ASSERT_GE(seeds.size(), 12u);
  SegmentationOptions o = with_centred_seeds({});
  o.exact_flood = true;
  ASSERT_LT(median_edge_length(w.mesh), o.smoothing.contacts.plane_fine_below);  // the premise
  ToothSegmenter seg(w.mesh, o);
  seg.set_seeds(seeds);
  auto at = [&](size_t i) { return w.mesh.positions[static_cast<size_t>(seeds[i].vertex)]; };
  int steps = 0, exact = 0;
  std::string differences;  // vertices differing from a full run, per step
  auto check = [&](const std::string& what) {
    const int d = differing(seg.labels(), seg.full_run_labels());
    // measured 0-25 vertices of 50k: 0 6 0 25 2 0 (before the crown centres of round 17, seg17c, 0-6; 0-7
    // with one plane sweep only); the flood itself stays a full run's (ExactFloodEqualsAFullRun)
    EXPECT_LE(d, 30) << what;
    ++steps;
    exact += d == 0;
    if (!differences.empty()) differences.push_back(' ');
    differences.append(std::to_string(d));
    if (d > 0) seg.set_seeds(seg.seeds());
  };
  for (size_t i : {2u, 5u, 8u}) {
    seg.paint({w.mesh.positions[static_cast<size_t>(outline_vertex_near(seg, seeds[i].fdi, at(i)))], 0.8,
               PaintMode::kAdd});
    check("add dab " + std::to_string(i));
  }
  for (size_t i : {3u, 6u, 9u}) {
    seg.move_seed(static_cast<int>(i), nearest_vertex(w.mesh, at(i) + (at(i + 1) - at(i)).normalized()));
    check("seed moved " + std::to_string(i));
  }
  ::testing::Test::RecordProperty("exact_steps", std::to_string(exact) + " of " + std::to_string(steps));
  ::testing::Test::RecordProperty("differing_vertices", differences);
  EXPECT_GE(2 * exact, steps);
}

// Seeded mode on a fine arch (orthoset synth's defaults, 0.29 mm edges): a seed moved next to a premolar or
// molar changes that tooth's direction across the arch, so its crown centre (kept between changes, found
// again only where its inputs changed: CrownCentreState) must be found again; grooves painted across a
// premolar's core change its centre through the barrier, and so do the strokes' undos. Each step's flood
// stays within a few vertices of a full run's (full_run_labels finds every centre from scratch; the outline
// steps are off, as in CrownShapedSeedMovesEqualAFullRun, so that the labels are the flood's). Measured 5 2 2
// 2 2 2 3 3 2 of 50k vertices (2 carried from the first move on: never set again); the same with every
// centre found from scratch on each change (a scratch switch, not kept), so not the centres' state.
TEST(ToothSegmenterIncremental, SeedMovesNextToCentredTeethEqualAFullRunOnAFineArch) {
  auto [w, seeds] = centred_synthetic_upper_arch(3);
  auto index_of = [&](int fdi) {
    for (size_t i = 0; i < seeds.size(); ++i)
      if (seeds[i].fdi == fdi) return static_cast<int>(i);
    return -1;
  };
  for (int fdi : {13, 14, 15, 16, 17, 24, 25}) ASSERT_GE(index_of(fdi), 0) << fdi;
  ASSERT_LT(index_of(18), 0);  // 17 ends the row: no metric, its centre turns with the line to 16 only
  // The premolars' and first molars' seeds 1.5 mm across the arch from their crowns' centres (on a cusp, as a
  // user may click): their floods start from crown centres too.
  for (int fdi : {14, 15, 16, 24, 25, 26}) {
    ToothSeed& t = seeds[static_cast<size_t>(index_of(fdi))];
    const Vec3 p = w.mesh.positions[static_cast<size_t>(t.vertex)];
    const Vec3 a =
        w.mesh.positions[static_cast<size_t>(seeds[static_cast<size_t>(index_of(fdi + 1))].vertex)] -
        w.mesh.positions[static_cast<size_t>(seeds[static_cast<size_t>(index_of(fdi - 1))].vertex)];
    t.vertex = nearest_vertex(w.mesh, p + 1.5 * a.cross(Vec3::UnitZ()).normalized());
  }
  SegmentationOptions o = flood_only_seeded_options();
  ToothSegmenter seg(w.mesh, o);
  seg.set_seeds(seeds);
  auto at = [&](int fdi) {
    return w.mesh.positions[static_cast<size_t>(seg.seeds()[static_cast<size_t>(index_of(fdi))].vertex)];
  };
  int steps = 0;
  std::string differences;  // vertices differing from a full run, per step
  auto check = [&](const std::string& what) {
    const int d = differing(seg.labels(), seg.full_run_labels());
    EXPECT_LE(d, 10) << what;
    ++steps;
    if (!differences.empty()) differences.push_back(' ');
    differences.append(std::to_string(d));
  };
  // 15 moved 2 mm towards 16 (14's and 16's directions across change), then back.
  const Vec3 p15 = at(15);
  seg.move_seed(index_of(15), nearest_vertex(w.mesh, p15 + 2.0 * (at(16) - p15).normalized()));
  check("15 moved");
  seg.move_seed(index_of(15), seeds[static_cast<size_t>(index_of(15))].vertex);
  check("15 moved back");
  // 16 moved 1.5 mm across the arch (towards the palate's side of the line 15-17): 15's and 17's directions
  // across turn.
  const Vec3 p16 = at(16), row = (at(17) - at(15)).normalized();
  const Vec3 across16 = row.cross(Vec3::UnitZ()).normalized();
  seg.move_seed(index_of(16), nearest_vertex(w.mesh, p16 + 1.5 * across16));
  check("16 moved across");
  // 13 (no centre of its own) moved 1 mm towards 12: 14's direction across changes.
  const Vec3 p13 = at(13);
  seg.move_seed(index_of(13), nearest_vertex(w.mesh, p13 + 1.0 * (at(12) - p13).normalized()));
  check("13 moved");
  // Grooves painted 2 mm across the arch from 24's seed on both sides (through its core: the centre moves
  // or goes), then undone after 25 moved.
  const Vec3 p24 = at(24), across24 = (at(25) - at(23)).cross(Vec3::UnitZ()).normalized();
  for (const double side : {1.0, -1.0}) {
    seg.paint({w.mesh.positions[static_cast<size_t>(nearest_vertex(w.mesh, p24 + 2.0 * side * across24))],
               1.0, PaintMode::kAdd});
    check("groove on 24");
  }
  seg.move_seed(index_of(25), nearest_vertex(w.mesh, at(25) + 1.0 * (at(26) - at(25)).normalized()));
  check("25 moved after the grooves");
  seg.undo_paint();  // the undo gives back the feature before the stroke: seeds changed since, re-segmented
  seg.undo_paint();
  check("grooves undone");
  seg.move_seed(index_of(25), seeds[static_cast<size_t>(index_of(25))].vertex);
  check("25 moved back");
  EXPECT_EQ(steps, 9);
  ::testing::Test::RecordProperty("differing_vertices", differences);
}

TEST(ToothSegmenterIncremental, CorrectionsAgreeWithAFullRun) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-065-lower", "t3ds-013H18FF-upper", "iosseg-011-upper"}) {
    const Scan s = load(id);
    const std::vector<ToothSeed> seeds = gt_seeds(s);
    ASSERT_GE(seeds.size(), 8u) << id;
    SegmentationOptions o = with_centred_seeds({});
    o.exact_flood = true;
    ToothSegmenter seg(s.mesh, o);
    seg.set_seeds(seeds);
    const int bound = s.mesh.num_vertices() * 3 / 200;
    int steps = 0, exact = 0;
    auto check = [&](const std::string& what) {
      const int d = differing(seg.labels(), seg.full_run_labels());
      EXPECT_LE(d, bound) << id << ": " << what;
      ++steps;
      exact += d == 0;
      if (d > 0) seg.set_seeds(seg.seeds());  // the next step starts from a full run's labels
    };
    auto at = [&](size_t i) { return s.mesh.positions[static_cast<size_t>(seeds[i].vertex)]; };
    // Paint: a dab on an outline, an erasing dab on another, a groove across a crown and its erasure.
    seg.paint({s.mesh.positions[static_cast<size_t>(outline_vertex_near(seg, seeds[2].fdi, at(2)))], 0.8,
               PaintMode::kAdd});
    check("add dab");
    seg.paint({s.mesh.positions[static_cast<size_t>(outline_vertex_near(seg, seeds[5].fdi, at(5)))], 0.8,
               PaintMode::kErase});
    check("erase dab");
    const Vec3 across = (at(7) - at(6)).cross(Vec3::UnitZ()).normalized();
    std::vector<Vec3> groove;
    for (double u = -3; u <= 3; u += 0.3)
      groove.push_back(s.mesh.positions[static_cast<size_t>(
          nearest_vertex(s.mesh, at(6) + 0.35 * (at(7) - at(6)) + u * across))]);
    for (const Vec3& p : groove) seg.paint({p, 0.35, PaintMode::kAdd});
    check("groove");
    for (const Vec3& p : groove) seg.paint({p, 0.35, PaintMode::kErase});
    check("groove erased");
    // Seeds: moved 1 mm along the arch, one added on the gum side of a tooth, two teeth merged, one
    // renumbered to another type's number (its size limit changes).
    seg.move_seed(3, nearest_vertex(s.mesh, at(3) + (at(4) - at(3)).normalized()));
    check("seed moved");
    seg.add_seed(seeds[1].vertex == 0 ? 1 : nearest_vertex(s.mesh, at(1) + 1.5 * across), 0);
    check("seed added");
    seg.merge_teeth(seeds[0].fdi, seeds[1].fdi);
    check("merged");
    std::set<int> used;
    for (const ToothSeed& t : seg.seeds()) used.insert(t.fdi);
    int to = 10 * (seeds[4].fdi / 10) + 8;
    while (used.count(to) && to % 10 > 1) --to;
    seg.renumber(seeds[4].fdi, to);
    check("renumbered");
    // Undo and redo after the seed changes.
    ASSERT_TRUE(seg.undo_paint());
    check("undo");
    ASSERT_TRUE(seg.redo_paint());
    check("redo");
    EXPECT_GE(4 * exact, 3 * steps) << id << ": steps equal to a full run's";
    ::testing::Test::RecordProperty(id + "_exact_steps",
                                    std::to_string(exact) + " of " + std::to_string(steps));
    // A fresh segmenter given the same strokes and seeds has the same feature boundary.
    ToothSegmenter fresh(s.mesh, seg.options());
    for (const PaintStroke& stroke : seg.strokes()) fresh.paint(stroke);
    fresh.set_seeds(seg.seeds());
    EXPECT_EQ(fresh.boundary(), seg.boundary()) << id;
    EXPECT_EQ(fresh.labels(), seg.full_run_labels()) << id;
  }
}

// Undo and redo give back the exact labels while no seed changed; after a seed change they give back the
// feature boundary exactly (a fresh segmenter's with the strokes left) and re-segment around it.
TEST(ToothSegmenterIncremental, UndoAndRedoGiveBackTheExactLabels) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const Scan s = load("iosseg-065-lower");
  const std::vector<ToothSeed> seeds = gt_seeds(s);
  ToothSegmenter seg(s.mesh, with_centred_seeds({}));
  seg.set_seeds(seeds);
  const std::vector<int> l0 = seg.labels();
  const std::vector<char> b0 = seg.boundary();
  auto at = [&](size_t i) { return s.mesh.positions[static_cast<size_t>(seeds[i].vertex)]; };
  seg.paint({s.mesh.positions[static_cast<size_t>(outline_vertex_near(seg, seeds[2].fdi, at(2)))], 1.0,
             PaintMode::kAdd});
  const std::vector<int> l1 = seg.labels();
  const std::vector<char> b1 = seg.boundary();
  // A groove drawn across the first tooth's crown, 2 mm from its seed towards the next one, dab by dab.
  const Vec3 dir = (at(1) - at(0)).normalized();
  const Vec3 across = dir.cross(Vec3::UnitZ()).normalized();
  std::vector<PaintStroke> groove;
  for (double u = -4; u <= 4; u += 0.25)
    groove.push_back(
        {s.mesh.positions[static_cast<size_t>(nearest_vertex(s.mesh, at(0) + 2.0 * dir + u * across))], 0.35,
         PaintMode::kAdd});
  for (const PaintStroke& p : groove) seg.paint(p);
  const std::vector<int> l2 = seg.labels();
  EXPECT_NE(l1, l0);
  EXPECT_NE(l2, l1);
  for (size_t i = 0; i < groove.size(); ++i) ASSERT_TRUE(seg.undo_paint());
  EXPECT_EQ(seg.labels(), l1);
  EXPECT_EQ(seg.boundary(), b1);
  ASSERT_TRUE(seg.undo_paint());
  EXPECT_EQ(seg.labels(), l0);
  EXPECT_EQ(seg.boundary(), b0);
  for (size_t i = 0; i <= groove.size(); ++i) ASSERT_TRUE(seg.redo_paint());
  EXPECT_EQ(seg.labels(), l2);
  EXPECT_FALSE(seg.redo_paint());
  // A seed moved and back, then every stroke undone: the boundary is the one before any stroke, exactly,
  // and the labels are (nearly) a full run's.
  seg.move_seed(4, seg.topology().vertex_neighbors(seeds[4].vertex)[0]);
  seg.move_seed(4, seeds[4].vertex);
  for (size_t i = 0; i <= groove.size(); ++i) ASSERT_TRUE(seg.undo_paint());
  EXPECT_FALSE(seg.undo_paint());
  EXPECT_EQ(seg.boundary(), b0);
  EXPECT_LE(differing(seg.labels(), seg.full_run_labels()), s.mesh.num_vertices() / 200);
  ASSERT_TRUE(seg.redo_paint());
  EXPECT_EQ(seg.boundary(), b1);
}

// A number sets a tooth's size limit and free radius: renumbering re-grows it as a full run with the new
// number does (exact flood, outline steps off: equal labels); relabel only renames.
TEST(ToothSegmenterIncremental, RenumberingGrowsTheToothAsAFullRunDoes) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  SegmentationOptions o = flood_only_seeded_options();
  const Scan s = load("iosseg-065-lower");
  const std::vector<ToothSeed> seeds = gt_seeds(s);
  ToothSegmenter seg(s.mesh, o);
  seg.set_seeds(seeds);
  // A canine numbered as a molar of its quadrant that the scan does not hold (a larger size limit).
  int canine = -1;
  for (const ToothSeed& t : seeds)
    if (t.fdi % 10 == 3) canine = t.fdi;
  ASSERT_GT(canine, 0);
  std::set<int> used;
  for (const ToothSeed& t : seeds) used.insert(t.fdi);
  int molar = 10 * (canine / 10) + 8;
  while (used.count(molar)) --molar;
  ASSERT_GE(molar % 10, 6);
  const int before = count_label(seg.labels(), canine);
  seg.renumber(canine, molar);
  EXPECT_EQ(count_label(seg.labels(), canine), 0);
  auto renumbered = seeds;
  for (ToothSeed& t : renumbered)
    if (t.fdi == canine) t.fdi = molar;
  ToothSegmenter full(s.mesh, o);
  full.set_seeds(renumbered);
  EXPECT_EQ(seg.labels(), full.labels());
  EXPECT_NE(count_label(seg.labels(), molar), before) << "the molar's size limit changes the flood";
  const std::vector<int> grown = seg.labels();
  seg.relabel(molar, 99);
  EXPECT_EQ(count_label(seg.labels(), 99), count_label(grown, molar));
}

// A renumbering that changes only the tooth's cell (seg15c's cell rule: an upper central incisor numbered
// as the lateral incisor the scan lacks; both keep round limits, and with no crown-width margins the same
// size limit and free radius) re-grows the tooth and its neighbours as a full run does.
TEST(ToothSegmenterIncremental, RenumberingThatChangesOnlyTheCellRegrows) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  SegmentationOptions o = flood_only_seeded_options();
  o.crown_radius_margin = -1;
  o.free_radius_margin = -1;
  o.growing.cell_margin = 0;  // the cells bind wherever a tooth reaches past its share of the way
  const Scan s = load("iosseg-098-upper");
  std::vector<ToothSeed> seeds = gt_seeds(s);
  std::erase_if(seeds, [](const ToothSeed& t) { return t.fdi == 12; });
  ASSERT_EQ(std::count_if(seeds.begin(), seeds.end(), [](const ToothSeed& t) { return t.fdi == 11; }), 1);
  ToothSegmenter seg(s.mesh, o);
  seg.set_seeds(seeds);
  const std::vector<int> before = seg.labels();
  seg.renumber(11, 12);
  auto renumbered = seeds;
  for (ToothSeed& t : renumbered)
    if (t.fdi == 11) t.fdi = 12;
  ToothSegmenter full(s.mesh, o);
  full.set_seeds(renumbered);
  EXPECT_EQ(seg.labels(), full.labels());
  // The cell changes the flood (else this would test nothing): the renamed labels are not a full run's.
  std::vector<int> renamed = before;
  for (int& l : renamed)
    if (l == 11) l = 12;
  EXPECT_GT(differing(renamed, full.labels()), 0);
}

}  // namespace
}  // namespace orthoset
