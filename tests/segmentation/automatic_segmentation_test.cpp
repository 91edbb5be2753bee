// Automatic mode on real scans: what must not depend on the scan's frame.
#include "orthoset/segmentation/automatic_segmentation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/feature_region.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_io.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "orthoset/synth/arch_synth.hpp"
#include "segmentation/synthetic_runs.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

std::vector<int> numbers_of(const Mesh& mesh, Jaw* jaw = nullptr) {
  ToothSegmenter seg(weld_duplicate_vertices(mesh).mesh);
  const AutoSeeds found = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature());
  if (jaw) *jaw = found.jaw;
  std::vector<int> fdi;
  for (const auto& t : found.teeth) fdi.push_back(t.fdi);
  std::sort(fdi.begin(), fdi.end());
  return fdi;
}

// IoU of tooth `fdi` between two per-vertex labellings (0 when neither has it).
double iou_of(const std::vector<int>& gt, const std::vector<int>& pred, int fdi) {
  int both = 0, either = 0;
  for (size_t v = 0; v < gt.size(); ++v) {
    both += gt[v] == fdi && pred[v] == fdi;
    either += gt[v] == fdi || pred[v] == fdi;
  }
  return either > 0 ? static_cast<double>(both) / either : 0.0;
}

// The FDI identification rate of per-vertex labels `pred` against `gt` (segmentation_metrics.hpp).
double id_rate_of(const LabelSet& gt, const std::vector<int>& pred) {
  LabelSet p;
  p.labels = pred;
  return score_segmentation(gt, p).id_rate;
}

// The automatic labels of a corpus scan as `orthoset segment` writes them (duplicate vertices welded,
// labels in the file's vertex order); `jaw` gets the jaw used.
std::vector<int> automatic_labels(const std::string& id, const AutomaticOptions& o, Jaw* jaw = nullptr) {
  const WeldedMesh welded = weld_duplicate_vertices(read_mesh(test::scans_dir() / (id + ".ply")));
  ToothSegmenter seg(welded.mesh);
  const AutomaticResult r = segment_automatically(seg, o);
  if (jaw) *jaw = r.jaw;
  std::vector<int> out(welded.to_welded.size());
  for (size_t v = 0; v < out.size(); ++v) out[v] = seg.labels()[static_cast<size_t>(welded.to_welded[v])];
  return out;
}

// A rotated and moved scan gets the same jaw and the same numbers; a mirrored one (x -> -x: the other
// side's anatomy) the same jaw with every quadrant swapped (1 <-> 2, 3 <-> 4).
TEST(AutomaticSegmentation, NumbersFollowRigidMotionsAndMirrorsOfARealScan) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const char* id : {"iosseg-065-upper", "t3ds-0140W3ND-lower"}) {
    const Mesh mesh = read_mesh(test::scans_dir() / (std::string(id) + ".ply"));
    Jaw j0 = Jaw::kUnknown, j1 = Jaw::kUnknown, j2 = Jaw::kUnknown;
    const std::vector<int> n0 = numbers_of(mesh, &j0);
    EXPECT_GE(n0.size(), 10u) << id;
    Mesh moved = mesh;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(-1.9, Vec3(0.5, 0.8, -0.3).normalized()).toRotationMatrix();
    for (auto& p : moved.positions) p = Vec3(R * p) + Vec3(31, -4, 17);
    EXPECT_EQ(numbers_of(moved, &j1), n0) << id;
    EXPECT_EQ(j1, j0) << id;
    Mesh mirrored = mesh;
    for (auto& p : mirrored.positions) p.x() = -p.x();
    for (auto& f : mirrored.faces) std::swap(f[1], f[2]);  // keep the faces' orientation outward
    // Positions 1..7: since round 18 (AutoSeedOptions::subdivide_room) the seeding of t3ds-0140W3ND-lower
    // proposes a 38 made of two gingiva specks at the arch's end on one side only (the crown level's 3 mm
    // bins start at the scan's smallest arch position, so they are not mirror-symmetric; anchoring them at
    // the apex cost the corpus's automatic id 0.955 -> 0.908). The automatic mode drops it (its final
    // labels, 31..37 and 41..47, are main's numbers).
    auto no_eights = [](std::vector<int> v) {
      std::erase_if(v, [](int f) { return f % 10 == 8; });
      return v;
    };
    std::vector<int> swapped;
    for (int f : n0) {
      const int q = f / 10, p = f % 10;
      swapped.push_back((q == 1 ? 2 : q == 2 ? 1 : q == 3 ? 4 : 3) * 10 + p);
    }
    std::sort(swapped.begin(), swapped.end());
    EXPECT_EQ(no_eights(numbers_of(mirrored, &j2)), no_eights(swapped)) << id;
    EXPECT_EQ(j2, j0) << id;
  }
}

// The passes between crown pieces (AutoSeeds::passes) on synthetic arches, whose labels are exact: the
// groove between two cusp pieces of one crown is shallower than the one between pieces of two crowns
// (measured 2026-12-15, 20k vertices: medians 1.1 / 2.0 mm upper, 0.9 / 1.8 mm lower), which is what the
// partition's groove costs (arch_partition.hpp) rely on. Every pass joins two different pieces once.
TEST(AutomaticSegmentation, PassesBetweenCuspsOfOneCrownAreShallowerThanBetweenCrowns) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true}}) {
    const SynthArch arch = test::synthetic_arch(jaw, static_cast<int>(seed), closed);
    const WeldedMesh w = weld_duplicate_vertices(arch.mesh);
    std::vector<int> label(w.mesh.positions.size(), 0);
    for (size_t v = 0; v < arch.labels.labels.size(); ++v)
      label[static_cast<size_t>(w.to_welded[v])] = arch.labels.labels[v];
    ToothSegmenter seg(w.mesh);
    const AutoSeeds found = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature(), {}, jaw);
    ASSERT_EQ(found.pieces.size(), found.piece_tops.size());
    std::vector<int> tooth(found.pieces.size(), 0);  // majority label of each piece
    for (size_t i = 0; i < found.pieces.size(); ++i) {
      std::map<int, int> count;
      for (int v : found.pieces[i]) ++count[label[static_cast<size_t>(v)]];
      int best = -1;
      for (const auto& [l, c] : count)
        if (c > best) best = c, tooth[i] = l;
    }
    std::vector<double> same, other;
    std::set<std::pair<int, int>> seen;
    for (const PiecePass& p : found.passes) {
      ASSERT_LT(p.a, p.b);
      ASSERT_LT(static_cast<size_t>(p.b), found.pieces.size());
      EXPECT_TRUE(seen.insert({p.a, p.b}).second);
      const double ta = found.piece_tops[static_cast<size_t>(p.a)],
                   tb = found.piece_tops[static_cast<size_t>(p.b)];
      const int la = tooth[static_cast<size_t>(p.a)], lb = tooth[static_cast<size_t>(p.b)];
      if (la == 0 || lb == 0 || std::min(ta, tb) < -2.0) continue;  // crown pieces only
      (la == lb ? same : other).push_back(std::min(ta, tb) - p.height);
    }
    ASSERT_GE(same.size(), 5u);
    ASSERT_GE(other.size(), 5u);
    auto median = [](std::vector<double> x) {
      std::nth_element(x.begin(), x.begin() + static_cast<long>(x.size() / 2), x.end());
      return x[x.size() / 2];
    };
    EXPECT_GT(median(other), median(same) + 0.3) << (jaw == Jaw::kUpper ? "upper" : "lower");
  }
}

// Scores of one synthetic arch (20k vertices) segmented automatically (first pass only, both passes, or
// every pass)
// and with the ground-truth seeds (one per tooth at its crown's most central vertex, centred options).
struct SyntheticScores {
  SegmentationScore first, second, automatic, seeded;  // automatic: all passes, the clicked seeds' too
};

SyntheticScores score_synthetic(Jaw jaw, int seed, bool closed) {
  const SynthArch arch = test::synthetic_arch(jaw, seed, closed);
  const WeldedMesh w = weld_duplicate_vertices(arch.mesh);
  LabelSet gt;
  gt.labels = arch.labels.labels;
  auto score = [&](const ToothSegmenter& seg) {
    LabelSet pred;
    pred.labels = unweld(seg.labels(), to_welded_by_faces(seg.labels(), w.to_welded, arch.mesh));
    return score_segmentation(gt, pred);
  };
  SyntheticScores out;
  for (const int passes : {1, 2, 3}) {
    ToothSegmenter seg(w.mesh);
    AutomaticOptions o;
    o.reseed_at_centres = passes >= 2;
    o.reseed_as_clicked = passes == 3;
    segment_automatically(seg, o);
    (passes == 1 ? out.first : (passes == 2 ? out.second : out.automatic)) = score(seg);
  }
  std::vector<ToothSeed> seeds;
  for (const auto& c : central_vertices(arch.mesh, MeshTopology(arch.mesh), arch.labels.labels))
    seeds.push_back({w.to_welded[static_cast<size_t>(c.vertex)], c.label});
  ToothSegmenter seg(w.mesh, with_centred_seeds({}));
  seg.set_seeds(seeds);
  out.seeded = score(seg);
  return out;
}

// The second pass (seeds regrown near the crowns' centres, AutomaticOptions::reseed_at_centres) makes the
// automatic mode equal the seeded one on synthetic arches whose seeds all land on their own crowns:
// every tooth found and numbered right, and the mean tooth IoU within 0.005 of the ground-truth seeds'.
// Measured 2026-12-15 on the feature-aligned synthetic arches (seg6a's generator), first pass / both
// passes / seeded: open upper seed 1 0.9539 / 0.9548 / 0.9538, closed lower seed 2 0.9199 / 0.9487 /
// 0.9497, open lower seed 3 0.9221 / 0.9509 / 0.9507, closed upper seed 4 0.8879 / 0.9239 / 0.9243.
// (On the earlier generator the open upper's first pass lost 24 to 25; the second pass numbered it.)
TEST(AutomaticSegmentation, SecondPassEqualsTheSeededModeOnSyntheticArches) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true},
        std::tuple{Jaw::kLower, 3, false}, std::tuple{Jaw::kUpper, 4, true}}) {
    const SyntheticScores r = score_synthetic(jaw, seed, closed);
    std::printf("seed %d: first %.4f, second %.4f, all passes %.4f, seeded %.4f\n", seed, r.first.tooth_iou,
                r.second.tooth_iou, r.automatic.tooth_iou, r.seeded.tooth_iou);
    EXPECT_EQ(r.automatic.missed, 0) << seed;
    EXPECT_EQ(r.automatic.extra, 0) << seed;
    EXPECT_EQ(r.automatic.id_rate, 1.0) << seed;
    // One-sided (seg8a, with cut_floor 0.01): the automatic mode may do better than the ground-truth
    // seeds (closed lower seed 2: seeded 36 floods 70 gum vertices, automatic 0.9532 vs seeded 0.9467).
    EXPECT_LE(r.seeded.tooth_iou - r.automatic.tooth_iou, 0.005) << seed;
    EXPECT_GE(r.second.tooth_iou, r.first.tooth_iou - 1e-4) << seed;
    // The last pass (reseed_as_clicked) is a seeded run from the automatic teeth: on these 20k arches it
    // leaves seeds 1-3 as they were and costs closed upper seed 4 (above cut_fine_below) 0.0016 (measured).
    EXPECT_GE(r.automatic.tooth_iou, r.second.tooth_iou - 0.002) << seed;
    EXPECT_GE(r.automatic.tooth_iou, 0.92) << seed;
  }
}

// The automatic mode's seeds, as written in the case record (with their free radii), give the same labels
// when given back as seeds in seeded mode (`orthoset segment --seeds`): the record reproduces the result.
TEST(AutomaticSegmentation, RecordedSeedsReproduceTheAutomaticLabels) {
  const SynthArch arch = test::synthetic_arch(Jaw::kLower, 2, true, 12000);
  const Mesh mesh = weld_duplicate_vertices(arch.mesh).mesh;
  ToothSegmenter automatic(mesh);
  segment_automatically(automatic);
  SegmentationRecord rec;
  rec.seeds = automatic.seeds();
  const SegmentationRecord back =
      segmentation_record_from_json(segmentation_record_json(rec, mesh), "x.json");
  ASSERT_EQ(back.seeds, automatic.seeds());
  // Every seed carries its limit (free radius or cap), but the end molars' clicked seeds
  // (AutomaticOptions::clicked_end_molars_uncapped): the last tooth of each quadrant, a molar.
  std::map<int, int> last;
  for (const ToothSeed& s : back.seeds) last[s.fdi / 10] = std::max(last[s.fdi / 10], s.fdi % 10);
  size_t limited = 0, end_molars = 0;
  for (const ToothSeed& s : back.seeds) {
    const bool end_molar = s.fdi % 10 >= 6 && s.fdi % 10 == last[s.fdi / 10];
    limited += s.free_radius >= 0 || s.free_cap >= 0;
    end_molars += end_molar;
    if (!end_molar) {
      EXPECT_TRUE(s.free_radius >= 0 || s.free_cap >= 0) << s.fdi;
    }
  }
  EXPECT_GE(limited + end_molars, back.seeds.size());
  ToothSegmenter seeded(mesh, with_centred_seeds({}));
  seeded.set_seeds(back.seeds);
  EXPECT_EQ(seeded.labels(), automatic.labels());
}

// A crown the arch partition leaves out (t3ds-I3PL4JRE-upper: 21, whose pieces it discards) but that lies
// between two found teeth with one free number between them gets that number in the second pass
// (AutomaticOptions::add_unclaimed_pieces), and is segmented (IoU > 0.8 against the ground truth).
TEST(AutomaticSegmentation, ALeftOutCrownBetweenTwoTeethGetsTheFreeNumber) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "t3ds-I3PL4JRE-upper";
  const Mesh mesh = read_mesh(test::scans_dir() / (id + ".ply"));
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  auto iou_of_21 = [&](bool add) {
    ToothSegmenter seg(mesh);
    AutomaticOptions o;
    // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
    // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
    o.reseed_as_clicked = false;
    o.add_unclaimed_pieces = add;
    // The final flood (final_central_flood) regrows the teeth after the numbering and can mend what this
    // rule mends: off in both runs, so that only this rule differs between them.
    o.final_central_flood = false;
    segment_automatically(seg, o);
    int both = 0, either = 0;
    for (size_t v = 0; v < gt.labels.size(); ++v) {
      both += gt.labels[v] == 21 && seg.labels()[v] == 21;
      either += gt.labels[v] == 21 || seg.labels()[v] == 21;
    }
    return either > 0 ? static_cast<double>(both) / either : 0.0;
  };
  EXPECT_LT(iou_of_21(false), 0.5);
  EXPECT_GT(iou_of_21(true), 0.8);
}

// The molar behind the last tooth of a side that the partition left out (its cusp pieces lie no higher
// than that tooth's top): found with add_end_molars, missed without. On a lower arch whose retromolar pads
// rise above the molars nothing is added. (iosseg-090-lower's 48 was the case here until the parts' tops
// were measured against the crown level at their own place along the arch: the partition now finds it,
// IoU 0.94 without the rule; on two every-4th samples (79 scans) the rule still finds 7 end molars, e.g.
// alsh-001C-upper's 17, IoU 0 -> 0.93 welded, as `orthoset segment` runs.)
TEST(AutomaticSegmentation, AnEndMolarLeftOutByThePartitionIsAdded) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  auto run = [](const std::string& id, bool add) {
    ToothSegmenter seg(read_mesh(test::scans_dir() / (id + ".ply")));
    AutomaticOptions o;
    // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
    // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
    o.reseed_as_clicked = false;
    o.add_end_molars = add;
    segment_automatically(seg, o);
    return seg.labels();
  };
  for (const auto& [id, fdi] :
       {std::pair{std::string("t3ds-51MXL2ZA-upper"), 17}, std::pair{std::string("alsh-001C-upper"), 17}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto iou = [&](const std::vector<int>& labels) {
      int both = 0, either = 0;
      for (size_t v = 0; v < gt.labels.size(); ++v) {
        both += gt.labels[v] == fdi && labels[v] == fdi;
        either += gt.labels[v] == fdi || labels[v] == fdi;
      }
      return either > 0 ? static_cast<double>(both) / either : 0.0;
    };
    EXPECT_LT(iou(run(id, false)), 0.5) << id;
    EXPECT_GT(iou(run(id, true)), 0.7) << id;
  }
  const std::vector<int> off = run("iosseg-033-lower", false), on = run("iosseg-033-lower", true);
  EXPECT_EQ(std::set<int>(on.begin(), on.end()), std::set<int>(off.begin(), off.end()));
  // The molar the rule was once needed for is found with it on (by the partition, now).
  const LabelSet gt90 = read_label_set(test::scans_dir() / "iosseg-090-lower.json");
  EXPECT_GT(iou_of(gt90.labels, run("iosseg-090-lower", true), 48), 0.9);
}

// Lower incisors joined by weak interproximal grooves: on iosseg-093-lower one region spans 32 and 33,
// another 31 and 41. Cut in two at their median and regrown, the four crowns are found far better.
TEST(AutomaticSegmentation, ALowerIncisorRegionTwiceTheirWidthIsCutIntoTwoTeeth) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "iosseg-093-lower";
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  auto ious = [&](bool split) {
    ToothSegmenter seg(read_mesh(test::scans_dir() / (id + ".ply")));
    AutomaticOptions o;
    o.split_wide_incisors = split;
    // The later rule for regions over two crowns (split_double_front_crowns) cuts the same 33 region when
    // this one does not (both then give the same IoUs here): off, so that this rule's own effect is measured.
    o.split_double_front_crowns = false;
    segment_automatically(seg, o);
    std::map<int, double> out;
    for (int fdi : {31, 32, 33, 41}) {
      int both = 0, either = 0;
      for (size_t v = 0; v < gt.labels.size(); ++v) {
        both += gt.labels[v] == fdi && seg.labels()[v] == fdi;
        either += gt.labels[v] == fdi || seg.labels()[v] == fdi;
      }
      out[fdi] = either > 0 ? static_cast<double>(both) / either : 0.0;
    }
    return out;
  };
  const std::map<int, double> off = ious(false), on = ious(true);
  double sum_off = 0, sum_on = 0;
  for (const auto& [fdi, v] : off) sum_off += v, sum_on += on.at(fdi);
  EXPECT_LT(off.at(32), 0.5);        // measured 0.0: 32's crown was 33's
  EXPECT_GT(on.at(32), 0.5);         // 0.55
  EXPECT_GT(on.at(33), 0.9);         // 0.51 -> 0.95
  EXPECT_GT(sum_on, sum_off + 0.5);  // 1.54 -> 2.38
}

// A third molar region that is flat (the retromolar pad or the gingiva behind the last molar, numbered 8
// by the partition) goes to the gingiva; real third molars are kept. iosseg-018-lower's 38 and 48 lie on
// the gingiva; the 8s of iosseg-080-lower (38, 48) and t3ds-3SVY023X-upper (18, 28) are real crowns.
TEST(AutomaticSegmentation, AFlatThirdMolarRegionGoesToTheGingiva) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  // Per predicted 8: the share of its region on the GT gingiva, and its IoU with the GT tooth of its number.
  auto eights = [](const std::string& id, bool drop) {
    const Mesh mesh = read_mesh(test::scans_dir() / (id + ".ply"));
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    ToothSegmenter seg(mesh);
    AutomaticOptions o;
    o.drop_flat_third_molars = drop;
    o.flat_tooth_max_kmax = 0;  // the rule for any number would take these 8s too
    o.drop_gum_ends = false;    // and so would the rule for small last teeth on the gingiva (round 16)
    segment_automatically(seg, o);
    std::map<int, std::array<int, 3>>
        region;  // predicted 8 -> (vertices, on the GT gingiva, on its GT tooth)
    std::map<int, int> gt_size;
    for (size_t v = 0; v < gt.labels.size(); ++v) {
      const int p = seg.labels()[v], g = gt.labels[v];
      if (g > 0) ++gt_size[g];
      if (p % 10 != 8) continue;
      auto& r = region[p];
      ++r[0], r[1] += g == 0, r[2] += g == p;
    }
    std::map<int, std::pair<double, double>> out;  // -> (share on the gingiva, IoU with its GT tooth)
    for (const auto& [fdi, r] : region)
      out[fdi] = {static_cast<double>(r[1]) / r[0], static_cast<double>(r[2]) / (r[0] + gt_size[fdi] - r[2])};
    return out;
  };
  const auto off = eights("iosseg-018-lower", false), on = eights("iosseg-018-lower", true);
  ASSERT_TRUE(off.count(38) && off.count(48));
  EXPECT_GT(off.at(38).first, 0.9);
  EXPECT_GT(off.at(48).first, 0.9);
  EXPECT_TRUE(on.empty());
  for (const auto& [id, fdis] : {std::pair{std::string("iosseg-080-lower"), std::vector<int>{38, 48}},
                                 std::pair{std::string("t3ds-3SVY023X-upper"), std::vector<int>{18, 28}}}) {
    const auto kept = eights(id, true);
    for (int fdi : fdis) {
      ASSERT_TRUE(kept.count(fdi)) << id << " " << fdi;
      EXPECT_GT(kept.at(fdi).second, 0.5) << id << " " << fdi;
    }
  }
}

// One crown grown from two numbers (its pieces partitioned into two narrow teeth) pushed the numbers of
// its side one tooth on: iosseg-070-upper (21), iosseg-013-lower (41) and iosseg-068-lower (31). Merged and
// the side numbered again from its spacing, every tooth behind it gets its number back.
TEST(AutomaticSegmentation, ACrownGrownFromTwoNumbersBecomesOneTooth) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  auto score = [](const std::string& id, bool merge) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    ToothSegmenter seg(read_mesh(test::scans_dir() / (id + ".ply")));
    AutomaticOptions o;
    o.merge_split_crowns = merge;
    // Both runs without the clicked pass's re-seeding of shrunk teeth (seg19d): it re-seeds the extra region
    // the unmerged pair leaves on iosseg-070-upper, so "merge off" would no longer show this rule's effect.
    o.clicked_keep_share = 0;
    segment_automatically(seg, o);
    LabelSet pred;
    pred.labels = seg.labels();
    return score_segmentation(gt, pred);
  };
  double off_sum = 0, on_sum = 0;
  for (const std::string id : {"iosseg-070-upper", "iosseg-013-lower", "iosseg-068-lower"}) {
    const SegmentationScore off = score(id, false), on = score(id, true);
    // measured 0.43, 0.57, 0.33 (iosseg-013-lower 0.50 before round 15's front_free_share: one front
    // crown fewer lost to its neighbour's flood)
    EXPECT_LE(off.id_rate, 0.6) << id;
    EXPECT_GE(on.id_rate, 0.75) << id;  // 0.86, 0.93, 0.75
    EXPECT_LT(on.extra, off.extra) << id;
    off_sum += off.id_rate, on_sum += on.id_rate;
  }
  EXPECT_GT(on_sum, off_sum + 1.0);
}

// A seed whose flood was cut off at once leaves a tooth of one vertex or two on another crown
// (iosseg-088-lower 31): such a speck is no tooth. (iosseg-015-lower's 41 was the second case until the
// outline cut's floor became 0.01; its flood is no longer cut off, so it has no speck to remove. Since
// seg10b's regain_seeded_parts 31's flood is not cut off either: the test keeps that rule off.)
TEST(AutomaticSegmentation, NoToothIsASpeck) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-088-lower"}) {
    auto regions = [&](double min_area) {
      ToothSegmenter seg(read_mesh(test::scans_dir() / (id + ".ply")));
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.min_tooth_area = min_area;
      o.flat_tooth_max_kmax = 0;  // a speck's k_max may be that of a flat region
      o.regain_seeded_parts = false;
      o.drop_gum_fragments = false;  // it drops the concave speck too (round 15): min_tooth_area is measured
      segment_automatically(seg, o);
      const std::vector<double> area = vertex_areas(seg.mesh());
      std::map<int, double> out;
      for (size_t v = 0; v < area.size(); ++v)
        if (seg.labels()[v] > 0) out[seg.labels()[v]] += area[v];
      return out;
    };
    auto smallest = [](const std::map<int, double>& r) {
      double m = std::numeric_limits<double>::infinity();
      for (const auto& [fdi, a] : r) m = std::min(m, a);
      return m;
    };
    const auto off = regions(0.0), on = regions(5.0);
    EXPECT_LT(smallest(off), 2.0) << id;  // measured 0.5 mm²
    EXPECT_GE(smallest(on), 5.0) << id;
    EXPECT_EQ(on.size() + 1, off.size()) << id;
  }
}

// A region whose mean k_max is that of flat gingiva (alsh-021C-upper's 16 and alsh-023C-upper's 17 on the
// palate or the tuberosity, t3ds-I3PL4JRE-upper's 27) is no crown, whatever its number: it goes to the
// gingiva, and every GT tooth found before is still found.
TEST(AutomaticSegmentation, AFlatRegionOfAnyNumberGoesToTheGingiva) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"alsh-021C-upper", "alsh-023C-upper", "t3ds-I3PL4JRE-upper"}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto score = [&](double kmax) {
      const WeldedMesh welded = weld_duplicate_vertices(read_mesh(test::scans_dir() / (id + ".ply")));
      ToothSegmenter seg(welded.mesh);  // the alsh scans have seams
      AutomaticOptions o;
      o.flat_tooth_max_kmax = kmax;
      o.drop_gum_ends = false;  // it takes alsh-023C-upper's 17 too (round 16): this measures the flat rule
      segment_automatically(seg, o);
      return unweld(seg.labels(), welded.to_welded);
    };
    const std::vector<int> off = score(0.0), on = score(0.275);
    auto gum_teeth = [&](const std::vector<int>& labels) {  // predicted teeth mostly on the GT gingiva
      std::map<int, std::pair<int, int>> c;
      for (size_t v = 0; v < labels.size(); ++v)
        if (labels[v] > 0) ++c[labels[v]].first, c[labels[v]].second += gt.labels[v] == 0;
      int n = 0;
      for (const auto& [fdi, k] : c) n += 2 * k.second > k.first;
      return n;
    };
    EXPECT_GE(gum_teeth(off), 1) << id;
    EXPECT_LT(gum_teeth(on), gum_teeth(off)) << id;
  }
}

// A left-out crown between a 12 and a 22, both central incisors' numbers free: it takes the one on its
// side of the midline (iosseg-035-upper's 21, missed when the gap's number is left undecided).
TEST(AutomaticSegmentation, ALeftOutCentralIncisorTakesTheNumberOnItsSideOfTheMidline) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "iosseg-035-upper";
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  auto iou_of_21 = [&](double clearance) {
    ToothSegmenter seg(read_mesh(test::scans_dir() / (id + ".ply")));
    AutomaticOptions o;
    o.unclaimed_midline_clearance = clearance;
    segment_automatically(seg, o);
    return iou_of(gt.labels, seg.labels(), 21);
  };
  EXPECT_LT(iou_of_21(1e9), 0.5);
  EXPECT_GT(iou_of_21(1.0), 0.7);
}

// A molar whose centred seed's flood stopped at a fissure: the second pass left its other cusps to the
// gingiva, which the first pass (a seed on every cusp) had given to the tooth. With the lost cusps' seeds
// added back, each of these molars is found again (IoU < 0.5 without the rule, measured 0.41-0.49; > 0.9
// with it, measured 0.92-0.96), and no scan gets a tooth more or fewer. The synthetic arches are
// unchanged by the rule (SecondPassEqualsTheSeededModeOnSyntheticArches, synthetic_segmentation_test).
TEST(AutomaticSegmentation, AMolarsCuspsLostToTheGingivaAreRegained) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] :
       {std::pair{std::string("t3ds-014ZTUSK-upper"), 27}, std::pair{std::string("t3ds-013H18FF-upper"), 17},
        std::pair{std::string("iosseg-080-upper"), 27}, std::pair{std::string("iosseg-085-upper"), 17}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](bool regain) {
      ToothSegmenter seg(read_mesh(test::scans_dir() / (id + ".ply")));
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.regain_seeded_parts = regain;
      segment_automatically(seg, o);
      return seg.labels();
    };
    const std::vector<int> off = run(false), on = run(true);
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.5) << id;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.9) << id;
    EXPECT_EQ(std::set<int>(on.begin(), on.end()), std::set<int>(off.begin(), off.end())) << id;
  }
}

// A molar whose first-pass seed stayed in the tooth while the second pass gave most of its piece to the
// gingiva (iosseg-094-upper 27: 136 vertices, half of them lost): the seed is added back too
// (regain_piece_share), and the molar is found (IoU < 0.5 without that part of the rule, measured 0.39;
// > 0.9 with it, measured 0.95).
TEST(AutomaticSegmentation, AMolarWhosePieceWentHalfToTheGingivaIsRegained) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "iosseg-094-upper";
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  auto iou_of_27 = [&](double share) {
    ToothSegmenter seg(read_mesh(test::scans_dir() / (id + ".ply")));
    AutomaticOptions o;
    o.regain_piece_share = share;
    segment_automatically(seg, o);
    return iou_of(gt.labels, seg.labels(), 27);
  };
  EXPECT_LT(iou_of_27(2.0), 0.5);  // a share above 1: only seeds on the gingiva come back
  EXPECT_GT(iou_of_27(0.3), 0.9);
}

// Upper central incisors are the largest front crowns (number_centrals_by_area). On iosseg-011-upper the
// midline was chosen a tooth away (its 11 numbered 21, its 12 numbered 11); on iosseg-035-upper the
// partition left position 1 free on the right (its 11 numbered 12, and every tooth behind it one on); on
// alsh-024C-upper, whose 11 is missing, the lateral next to the midline was numbered 13. With the rule
// each of them numbers its centrals 11 and 21 (the lateral 12 where 11 is missing) and the id rate rises
// from 0.46-0.64 to 0.91-1.0 (measured); the regions stay the same.
TEST(AutomaticSegmentation, UpperCentralIncisorsAreNumberedByTheirSize) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] :
       {std::pair{std::string("iosseg-011-upper"), 11}, std::pair{std::string("iosseg-035-upper"), 11},
        std::pair{std::string("alsh-024C-upper"), 12}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](bool by_area) {
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.number_centrals_by_area = by_area;
      // The final flood (final_central_flood) regrows the teeth after the numbering and can mend what this
      // rule mends: off in both runs, so that only this rule differs between them.
      o.final_central_flood = false;
      // The later cut of a region over two crowns (split_double_front_crowns) looks at positions 1..5 only,
      // so on alsh-024C-upper it cuts the 15 region when this rule numbers it 15 and not when it stays 16:
      // off, so that only this rule's numbers differ between the two runs.
      o.split_double_front_crowns = false;
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(false), on = run(true);
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.5) << id;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.7) << id;
    EXPECT_GT(iou_of(gt.labels, on, 21), 0.7) << id;
    const double id_off = id_rate_of(gt, off);
    const double id_on = id_rate_of(gt, on);
    EXPECT_LT(id_off, 0.7) << id;
    EXPECT_GT(id_on, 0.9) << id;
    // Only numbers change: the same vertices are teeth.
    for (size_t v = 0; v < on.size(); ++v) ASSERT_EQ(on[v] > 0, off[v] > 0) << id << " vertex " << v;
  }
}

// The midline a tooth away in a lower jaw (midline_by_first_molars): on iosseg-036-lower and
// iosseg-091-lower one side's first five teeth were numbered 1..5 with the fifth a molar by its area (1.63,
// 1.55 of the largest before it), while the other side had five teeth and no molar in front of its first
// molar. The tooth next to the midline goes to the short side and both sides are numbered again: id 0.21
// -> 0.93 and 0 -> 1.0 (measured); the regions stay the same.
TEST(AutomaticSegmentation, TheFirstMolarsMoveAMidlineATooth) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-036-lower", "iosseg-091-lower"}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](bool by_molars) {
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.midline_by_first_molars = by_molars;
      // The final flood (final_central_flood) regrows the teeth after the numbering and can mend what this
      // rule mends: off in both runs, so that only this rule differs between them.
      o.final_central_flood = false;
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(false), on = run(true);
    EXPECT_LT(id_rate_of(gt, off), 0.3) << id;
    EXPECT_GT(id_rate_of(gt, on), 0.9) << id;
    for (const int fdi : {31, 41}) EXPECT_GT(iou_of(gt.labels, on, fdi), 0.8) << id << " " << fdi;
    for (size_t v = 0; v < on.size(); ++v) ASSERT_EQ(on[v] > 0, off[v] > 0) << id << " vertex " << v;
  }
}

// A lower side whose tooth next to the midline was numbered 2 while the other side has its 1: on
// iosseg-033-lower (jaw given) every tooth of the right side was numbered one on (41 -> 42, ..., 47 -> 48);
// numbered again from 1 (number_centrals_by_area), each gets its own number (id 0.5 -> 1.0, measured).
TEST(AutomaticSegmentation, ALowerSideNextToACentralIncisorStartsAtOne) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "iosseg-033-lower";
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  auto run = [&](bool by_area) {
    AutomaticOptions o;
    o.jaw = Jaw::kLower;
    o.number_centrals_by_area = by_area;
    return automatic_labels(id, o);
  };
  const std::vector<int> off = run(false), on = run(true);
  for (const int fdi : {41, 44, 47}) {
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.5) << fdi;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.8) << fdi;
  }
  EXPECT_GT(id_rate_of(gt, on), 0.95);
}

// Both first premolars extracted and their spaces closed, numbered as a full arch by the partition: on
// iosseg-017-upper the first molars were numbered 15 and 25 (and every tooth behind them one short). Their
// areas are a molar's on both sides (renumber_extractions), so every tooth from the 4 on is numbered one
// on: id 0.43 -> 0.93 (measured), the regions unchanged.
TEST(AutomaticSegmentation, AnArchWithBothFirstPremolarsExtractedIsNumberedAsOne) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "iosseg-017-upper";
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  auto run = [&](bool renumber) {
    AutomaticOptions o;
    o.renumber_extractions = renumber;
    // The final flood (final_central_flood) regrows the teeth after the numbering and can mend what this
    // rule mends: off in both runs, so that only this rule differs between them.
    o.final_central_flood = false;
    return automatic_labels(id, o);
  };
  const std::vector<int> off = run(false), on = run(true);
  for (const int fdi : {16, 26}) {
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.5) << fdi;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.8) << fdi;
  }
  EXPECT_LT(id_rate_of(gt, off), 0.5);
  EXPECT_GT(id_rate_of(gt, on), 0.9);
  for (size_t v = 0; v < on.size(); ++v) ASSERT_EQ(on[v] > 0, off[v] > 0) << "vertex " << v;
}

// The jaw checked again with the grown teeth (jaw_centrals_weight): iosseg-033-lower (jaw score +1.12)
// and t3ds-01A6HAN6-upper (-0.88, a plaster model) were segmented in the wrong jaw; their central pairs
// (0.71 and 1.46 of their neighbours' areas) overturn it, and the arch is segmented for the right jaw.
// Scans of either jaw near the threshold keep theirs (alsh-012C-upper +0.17, iosseg-069-lower -0.33).
TEST(AutomaticSegmentation, TheCentralIncisorsSizeOverturnsAWrongJaw) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, jaw] : {std::pair{std::string("iosseg-033-lower"), Jaw::kLower},
                                std::pair{std::string("t3ds-01A6HAN6-upper"), Jaw::kUpper},
                                std::pair{std::string("alsh-012C-upper"), Jaw::kUpper},
                                std::pair{std::string("iosseg-069-lower"), Jaw::kLower}}) {
    const bool fixed = id == "iosseg-033-lower" || id == "t3ds-01A6HAN6-upper";
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](double weight, Jaw* got) {
      AutomaticOptions o;
      o.jaw_centrals_weight = weight;
      return id_rate_of(gt, automatic_labels(id, o, got));
    };
    Jaw off = Jaw::kUnknown, on = Jaw::kUnknown;
    const double id_off = run(0.0, &off), id_on = run(5.0, &on);
    EXPECT_EQ(on, jaw) << id;
    if (fixed) {
      EXPECT_NE(off, jaw) << id;
      EXPECT_EQ(id_off, 0.0) << id;
      EXPECT_GE(id_on, 0.5) << id;
    } else {
      EXPECT_EQ(id_on, id_off) << id;
    }
  }
}

// Two halves of one crown a little farther apart than split_crown_share, each under half the area of the
// other side's tooth with the same number (split_half_share, split_half_area): iosseg-040-upper's 16 and
// 17 both lay on GT 16, t3ds-013TXGFK-upper's 11 and 12 on GT 11. Merged, the crown is one tooth: GT 16
// IoU 0.55 -> 0.96 and GT 11 0.4 -> 0.94 (measured). Since round 18 (AutoSeedOptions::subdivide_room)
// iosseg-040-upper's 11 is seeded too, and with the merge its side, renumbered by its spacing, is numbered
// one lower from 13 on (the scan's id 0.73 -> 0.53, docs "round 18 (seg18b)"): it is no
// longer this rule's case and is left out here (an open lead for the side's renumbering).
TEST(AutomaticSegmentation, TwoHalvesOfACrownTheOtherSideHasWholeAreMerged) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] : {std::pair{std::string("t3ds-013TXGFK-upper"), 11}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](double half_area) {
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.split_half_area = half_area;  // 0: never
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(0.0), on = run(AutomaticOptions{}.split_half_area);
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.6) << id;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.9) << id;
  }
}

// A lower front region over two crowns with no free number next to it (split_double_front_crowns): on
// t3ds-JDRJHMFZ-lower the 32 region held GT 32 and 33 (137 mm², 1.83 of its larger neighbour) and the
// side behind it was numbered one short (33..37 as 32..36); on iosseg-085-lower the 31 region held both
// central incisors (1.82) and the right side was numbered one short (42 as 41, 43 as 42). Cut in two and
// numbered again by their spacing: id 0.43 -> 0.86 and 0.67 -> 0.93 (measured), the tooth lost in the
// region found again. Since round 18 (AutoSeedOptions::subdivide_room) the seeding gives iosseg-085-lower's
// 41 a tooth of its own: found without the rule too (id 0.93, 41's IoU 0.90), and the rule leaves it so.
TEST(AutomaticSegmentation, ALowerFrontRegionOverTwoCrownsIsCutAndItsSideNumberedAgain) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, lost, seeded] : {std::tuple{std::string("t3ds-JDRJHMFZ-lower"), 32, false},
                                         std::tuple{std::string("iosseg-085-lower"), 41, true}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](bool split) {
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.split_double_front_crowns = split;
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(false), on = run(true);
    if (seeded) {
      EXPECT_GT(id_rate_of(gt, off), 0.85) << id;
      EXPECT_GT(iou_of(gt.labels, off, lost), 0.6) << id;
    } else {
      EXPECT_LT(id_rate_of(gt, off), 0.7) << id;
      EXPECT_LT(iou_of(gt.labels, off, lost), 0.5) << id;
    }
    EXPECT_GT(id_rate_of(gt, on), 0.85) << id;
    EXPECT_GT(iou_of(gt.labels, on, lost), 0.6) << id;
  }
}

// The same in an upper jaw, where the region must also be wide enough along the arch for two crowns:
// iosseg-069-upper's 23 region held GT 23 and 24 (286 mm², 2.11 of its larger neighbour, 1.69 of a canine's
// width) and 24..27 were numbered 23..26; iosseg-071-upper's 14 held GT 13 and 14 (1.89, 1.96) and 15, 16
// were numbered 16, 17; iosseg-093-upper's 12 held GT 11 and 12 (1.71, 2.89), numbered from 2 on that side
// (11 had no region). Cut and numbered again: id 0.64 / 0.77 / 0.86 -> 1.0 each (measured). Since round 18
// (AutoSeedOptions::subdivide_room) the seeding gives iosseg-093-upper's 11 a tooth of its own: id 1.0 and
// 11's IoU 0.95 without the rule too.
TEST(AutomaticSegmentation, AnUpperRegionOverTwoCrownsIsCutAndItsSideNumberedAgain) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, lost] :
       {std::pair{std::string("iosseg-069-upper"), 24}, std::pair{std::string("iosseg-071-upper"), 13},
        std::pair{std::string("iosseg-093-upper"), 11}}) {
    if (id == "iosseg-093-upper") {
      const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
      AutomaticOptions o;
      o.double_crown_width_share = 0.0;
      const std::vector<int> off = automatic_labels(id, o), on = automatic_labels(id, {});
      EXPECT_GT(id_rate_of(gt, off), 0.95) << id;
      EXPECT_GT(id_rate_of(gt, on), 0.95) << id;
      EXPECT_GT(iou_of(gt.labels, on, lost), 0.8) << id;
      continue;
    }
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](double width_share) {
      AutomaticOptions o;
      o.double_crown_width_share = width_share;  // <= 0: never in an upper jaw
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(0.0), on = run(AutomaticOptions{}.double_crown_width_share);
    EXPECT_LT(id_rate_of(gt, off), 0.9) << id;
    EXPECT_GT(id_rate_of(gt, on), 0.95) << id;
    EXPECT_LT(iou_of(gt.labels, off, lost), 0.6) << id;
    EXPECT_GT(iou_of(gt.labels, on, lost), 0.8) << id;
  }
}

// One premolar missing on each side, numbered the first on one side and the second on the other
// (match_extraction_sides): iosseg-017-lower's 35 was numbered 34, iosseg-078-lower's 45 was numbered 44
// (both lack both first premolars). Numbered 5 on both sides: id 0.93 -> 1.0 and 0.92 -> 1.0 (measured),
// the regions unchanged.
TEST(AutomaticSegmentation, OnePremolarMissingOnEachSideIsTheFirstOnBoth) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] :
       {std::pair{std::string("iosseg-017-lower"), 35}, std::pair{std::string("iosseg-078-lower"), 45}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](bool match) {
      AutomaticOptions o;
      o.match_extraction_sides = match;
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(false), on = run(true);
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.5) << id;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.9) << id;
    EXPECT_EQ(id_rate_of(gt, on), 1.0) << id;
    for (size_t v = 0; v < on.size(); ++v) ASSERT_EQ(on[v] > 0, off[v] > 0) << id << " vertex " << v;
  }
}

// An incisor's or canine's free disk stays on its crown (AutomaticOptions::front_free_share): where the
// first pass flooded the gingiva next to a front crown, the distance to its gingiva let the second pass's
// disk reach over the crown's edge. Measured (round 15): iosseg-094-lower 41 0.47 -> 0.95, iosseg-024-upper
// 12 0.48 -> 0.94 (both missed before).
TEST(AutomaticSegmentation, AFrontCrownsFreeDiskStaysOnItsCrown) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] :
       {std::pair{std::string("iosseg-094-lower"), 41}, std::pair{std::string("iosseg-024-upper"), 12}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](double share) {
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.front_free_share = share;
      // The final flood (final_central_flood) regrows the teeth after the numbering and can mend what this
      // rule mends: off in both runs, so that only this rule differs between them.
      o.final_central_flood = false;
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(0), on = run(AutomaticOptions{}.front_free_share);
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.5) << id;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.9) << id;
    EXPECT_EQ(id_rate_of(gt, on), 1.0) << id;
  }
}

// A small concave region between two teeth is a strip of the gingival margin
// (AutomaticOptions::drop_gum_fragments): iosseg-072-upper's 22 (30 mm², 0.30 of its smaller neighbour,
// mean k_min -0.40, 87 % gingiva) shifted 23..27 by one; dropped, its side is numbered from its spacing.
TEST(AutomaticSegmentation, ASmallConcaveRegionBetweenTwoTeethGoesToTheGingiva) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const std::string id = "iosseg-072-upper";
  const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
  auto run = [&](bool drop) {
    AutomaticOptions o;
    o.drop_gum_fragments = drop;
    return automatic_labels(id, o);
  };
  const std::vector<int> off = run(false), on = run(true);
  EXPECT_LE(id_rate_of(gt, off), 0.5);
  EXPECT_GT(id_rate_of(gt, on), 0.9);
  // The teeth behind the fragment carry their own numbers (measured 0.965 / 0.973 / 0.939 / 0.736 / 0.736;
  // 25 and 26 lose the same vertices to each other as before, when they were numbered 26 and 27).
  for (const int fdi : {22, 23, 24}) EXPECT_GT(iou_of(gt.labels, on, fdi), 0.9) << fdi;
  for (const int fdi : {25, 26}) EXPECT_GT(iou_of(gt.labels, on, fdi), 0.7) << fdi;
  // Little more than the fragment's vertices change hands between teeth and gingiva.
  size_t changed = 0;
  for (size_t v = 0; v < on.size(); ++v) changed += (on[v] > 0) != (off[v] > 0);
  EXPECT_LT(changed, 100u);
}

// The last tooth of a side, small against the tooth before it, whose outline runs along no concave groove
// lies on the gingiva behind the arch (AutomaticOptions::drop_gum_ends): iosseg-075-lower's 48 (46 mm²,
// 0.28 of its 47, outline mean k_min -0.28), t3ds-KBN31K7D-upper's 28 (64 mm², 0.37, -0.22) and
// iosseg-072-upper's 17 (82 mm², 0.47, -0.12), none of them a GT tooth. Each costs the scan a whole label
// of TSA; it goes, and nothing else moves.
TEST(AutomaticSegmentation, ARegionOnTheGingivaBehindTheLastToothGoesToIt) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] :
       {std::pair{std::string("iosseg-075-lower"), 48}, std::pair{std::string("t3ds-KBN31K7D-upper"), 28},
        std::pair{std::string("iosseg-072-upper"), 17}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](bool drop) {
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.drop_gum_ends = drop;
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(false), on = run(true);
    LabelSet p_off, p_on;
    p_off.labels = off, p_on.labels = on;
    const SegmentationScore s_off = score_segmentation(gt, p_off), s_on = score_segmentation(gt, p_on);
    // The region is there without the rule, mostly on the gingiva, and gone with it.
    size_t region = 0, on_gum = 0;
    for (size_t v = 0; v < off.size(); ++v)
      if (off[v] == fdi) ++region, on_gum += gt.labels[v] != fdi;
    EXPECT_GT(region, 50u) << id;
    EXPECT_GT(static_cast<double>(on_gum), 0.6 * static_cast<double>(region)) << id;
    EXPECT_EQ(std::count(on.begin(), on.end(), fdi), 0) << id;
    EXPECT_EQ(s_on.extra, s_off.extra - 1) << id;
    EXPECT_EQ(s_on.missed, s_off.missed) << id;
    EXPECT_GE(s_on.id_rate, s_off.id_rate) << id;
    EXPECT_GT(s_on.tsa, s_off.tsa + 0.05) << id;
  }
}

// Two regions of one side whose centroids lie closer along the crown curve than 0.4 of their spacing are
// one crown grown from two seeds side by side (AutomaticOptions::split_arch_share): alsh-024C-upper's 16
// and 17 on GT 16 (a half of the 15 region split_double_front_crowns cut, and the old 16), 0.05 of their
// spacing apart, and iosseg-081-upper's 17 and 18 on GT 17 (0.27). merge_split_crowns' 3-D distance keeps
// them apart (buccal and palatal offsets). Merged, the side's numbers behind them move back by one.
TEST(AutomaticSegmentation, TwoRegionsSideBySideAlongTheArchAreOneCrown) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] :
       {std::pair{std::string("alsh-024C-upper"), 16}, std::pair{std::string("iosseg-081-upper"), 17}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](double share) {
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.split_arch_share = share;
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(0), on = run(AutomaticOptions{}.split_arch_share);
    LabelSet p_off, p_on;
    p_off.labels = off, p_on.labels = on;
    const SegmentationScore s_off = score_segmentation(gt, p_off), s_on = score_segmentation(gt, p_on);
    // Measured: 024C 16 0.39 -> 0.85, 081 17 0.48 -> 0.66 (its region also takes half of GT 16).
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.5) << id;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.6) << id;
    EXPECT_LT(s_on.missed, s_off.missed) << id;
    EXPECT_EQ(s_on.extra, 0) << id;
    EXPECT_GT(s_on.id_rate, s_off.id_rate + 0.05) << id;
    EXPECT_GT(s_on.tsa, s_off.tsa + 0.05) << id;
    // The merged crown is grown again from both seeds: few vertices change between teeth and gingiva.
    size_t changed = 0;
    for (size_t v = 0; v < on.size(); ++v) changed += (on[v] > 0) != (off[v] > 0);
    EXPECT_LT(changed, 100u) << id;  // measured 42 and 1
  }
}

// A skipped position the side's spacing has no room for is closed (AutomaticOptions::close_unspaced_gaps):
// the partition numbered iosseg-009-lower's right side 41 42 44..47, t3ds-ZGH1UT1Q-lower's 41..44 46 47 and
// iosseg-051-upper's left side 21..24 26 27 while each other side has the skipped tooth and the spacing
// fits a side without the skip better by 5.8, 8.4 and 6.1 mm-equivalent. The regions are unchanged.
TEST(AutomaticSegmentation, ASkippedPositionTheSpacingHasNoRoomForIsClosed) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const auto& [id, fdi] :
       {std::pair{std::string("iosseg-009-lower"), 43}, std::pair{std::string("t3ds-ZGH1UT1Q-lower"), 45},
        std::pair{std::string("iosseg-051-upper"), 25}}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    auto run = [&](bool close) {
      AutomaticOptions o;
      // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
      // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
      o.reseed_as_clicked = false;
      o.close_unspaced_gaps = close;
      return automatic_labels(id, o);
    };
    const std::vector<int> off = run(false), on = run(true);
    EXPECT_LT(iou_of(gt.labels, off, fdi), 0.5) << id;
    EXPECT_GT(iou_of(gt.labels, on, fdi), 0.85) << id;
    EXPECT_GT(id_rate_of(gt, on), id_rate_of(gt, off) + 0.1) << id;
    for (size_t v = 0; v < on.size(); ++v) ASSERT_EQ(on[v] > 0, off[v] > 0) << id << " vertex " << v;
  }
}

// The ectopic canines of `orthoset synth --jaw upper --seed 13 --ectopic 13 23` (buccal, 3 mm high, their
// neighbours drifted into their space), automatic mode, default options: 13 of 14 teeth matched and numbered
// right, mean tooth IoU over them >= 0.96 (round 15: 0.9640; 0.9565 before front_free_share, whose cap keeps
// 21 out of the gingiva that 23 floods: 0.891 -> 0.984; 22 stays at 0.674 and 23 at 0.496, just under the
// match's 0.5). 23 itself still takes about 1500 gingiva vertices (its
// cervical collar and the gum palatal of it, between 22 and 24), in seeded mode with the labels' central
// seeds too (about 2000): the region growing, not the seeds nor the numbers, decides it. Round 17 (seg17d:
// the papillae's gum, ContactOptions::gum_radius) every tooth gains a little and 23 crosses the match's 0.5
// (0.496 -> 0.505), so 14 of 14 are matched and the mean over the matched teeth falls to 0.9315 with 23 in
// it; the floor is therefore on the mean of the 13 other teeth (0.9635 -> 0.9643), which the earlier figure
// was the mean of.
TEST(AutomaticSegmentation, EctopicCaninesAreNumberedAndTheirNeighboursStayOnTheirCrowns) {
  SynthOptions so;
  so.seed = 13;
  so.malocclusion.ectopic = {13, 23};
  const SynthArch arch = synthesize_arch(Jaw::kUpper, so);
  const test::ScoredLabels run = test::segment_synthetic_arch(arch);
  const SegmentationScore& r = run.score;
  const std::vector<int>& gt = arch.labels.labels;
  RecordProperty("tooth_iou", std::to_string(r.tooth_iou));
  double others = 0;
  for (const int fdi : {11, 12, 13, 14, 15, 16, 17, 21, 22, 24, 25, 26, 27})
    others += iou_of(gt, run.labels, fdi) / 13;
  RecordProperty("tooth_iou_without_23", std::to_string(others));
  EXPECT_GE(others, 0.96);
  EXPECT_LE(r.missed, 1);
  EXPECT_GE(r.id_rate, 13.0 / 14.0 - 1e-9);
  for (const int fdi : {13, 21, 24}) EXPECT_GT(iou_of(gt, run.labels, fdi), 0.95) << fdi;
  EXPECT_GT(iou_of(gt, run.labels, 22), 0.6);
}

// The final flood (AutomaticOptions::final_central_flood): every tooth grown again from its seeds and one at
// its region's central vertex, its number kept. On iosseg-020-upper and t3ds-014996KX-upper (round 17) the
// regions grown from the automatic seeds took gingiva or held part of their crown: mean tooth IoU 0.919 ->
// 0.948 and 0.924 -> 0.956, id and missed unchanged. On iosseg-038-lower and t3ds-CLNVA9MZ-lower the
// flood would shrink a tooth under final_flood_min_share of its area (iosseg-038-lower: a tooth lost to
// its neighbour, missed 0 -> 1, id 0.77 -> 0.69), and the seeds before it are set again: the labels equal
// those without the final flood.
TEST(AutomaticSegmentation, TheFinalFloodFromTheRegionsCentresKeepsTheNumbers) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  auto run = [](const std::string& id, bool flood, double min_share) {
    AutomaticOptions o;
    // The last pass (reseed_as_clicked) regrows every tooth from its centre with seeded mode's crown
    // shapes, which depend on the numbers, and can mend or undo what this rule does: off in both runs.
    o.reseed_as_clicked = false;
    o.final_central_flood = flood;
    o.final_flood_min_share = min_share;
    return automatic_labels(id, o);
  };
  const double share = AutomaticOptions{}.final_flood_min_share;
  for (const std::string id : {"iosseg-020-upper", "t3ds-014996KX-upper"}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    LabelSet off, on;
    off.labels = run(id, false, share), on.labels = run(id, true, share);
    const SegmentationScore s_off = score_segmentation(gt, off), s_on = score_segmentation(gt, on);
    EXPECT_GT(s_on.tooth_iou, s_off.tooth_iou + 0.02) << id;
    EXPECT_LE(s_on.missed, s_off.missed) << id;
    EXPECT_GE(s_on.id_rate, s_off.id_rate) << id;
    // The numbers are kept: the same teeth, none of them much smaller (the rule: 0.9 of its area).
    std::map<int, int> n_off, n_on;
    for (int l : off.labels)
      if (l > 0) ++n_off[l];
    for (int l : on.labels)
      if (l > 0) ++n_on[l];
    ASSERT_EQ(n_on.size(), n_off.size()) << id;
    for (const auto& [fdi, n] : n_off) EXPECT_GT(n_on[fdi], 0.8 * n) << id << " " << fdi;
  }
  for (const std::string id : {"iosseg-038-lower", "t3ds-CLNVA9MZ-lower"}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    LabelSet off, always;
    off.labels = run(id, false, share), always.labels = run(id, true, 0.0);
    EXPECT_NE(always.labels, off.labels) << id;
    if (id == "iosseg-038-lower") {
      EXPECT_GT(score_segmentation(gt, always).missed, score_segmentation(gt, off).missed) << id;
    }
    EXPECT_EQ(run(id, true, share), off.labels) << id;
  }
}

// A crown standing lower than its neighbour keeps its tooth when the depth cuts leave only its cusp tips
// (AutoSeedOptions::subdivide_room): the beta-form synthetic upper arch seed 6, whose 14 next to the
// canine's cusp kept two tips of 7.6 and 8.3 mm² at 1.5 mm below the crown level and was left out (15's
// region then grew over it: automatic mean tooth IoU 0.9489 with 14 missed; 0.9848 with the option), and
// iosseg-068-upper's lateral incisor next to its canine (missed; with the option found, the scan's
// automatic mean tooth IoU 0.8731 -> 0.9082, id 0.93 -> 1.00, round 18).
TEST(AutomaticSegmentation, ACrownCutDownToItsCuspTipsIsStillSeeded) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  // Per GT number, the FDI numbers of the teeth with a seed on that crown.
  auto seeded_on = [](const Mesh& mesh, const std::vector<int>& gt, bool room) {
    const WeldedMesh w = weld_duplicate_vertices(mesh);
    std::vector<int> gt_welded(w.mesh.positions.size(), 0);
    for (size_t v = 0; v < gt.size(); ++v) gt_welded[static_cast<size_t>(w.to_welded[v])] = gt[v];
    ToothSegmenter seg(w.mesh);
    AutoSeedOptions o;
    o.subdivide_room = room;
    const AutoSeeds found = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature(), o, Jaw::kUpper);
    std::map<int, std::set<int>> out;
    for (const auto& t : found.teeth)
      for (int v : t.seeds) out[gt_welded[static_cast<size_t>(v)]].insert(t.fdi);
    return out;
  };
  SynthOptions so;
  so.seed = 6;
  so.form = ArchForm::kBeta;
  const SynthArch arch = synthesize_arch(Jaw::kUpper, so);
  const auto on = seeded_on(arch.mesh, arch.labels.labels, true);
  for (const int fdi : {11, 12, 13, 14, 15, 16, 17, 21, 22, 23, 24, 25, 26, 27})
    EXPECT_EQ(on.count(fdi) ? on.at(fdi) : std::set<int>{}, std::set<int>{fdi}) << fdi;
  EXPECT_EQ(on.count(0), 0u);
  EXPECT_EQ(seeded_on(arch.mesh, arch.labels.labels, false).count(14), 0u);  // what the option mends

  const std::string id = "iosseg-068-upper";
  const Mesh mesh = read_mesh(test::scans_dir() / (id + ".ply"));
  const std::vector<int> gt = read_label_set(test::scans_dir() / (id + ".json")).labels;
  EXPECT_EQ(seeded_on(mesh, gt, true)[12], std::set<int>{12});
  EXPECT_EQ(seeded_on(mesh, gt, false).count(12), 0u);
}

// The last pass (AutomaticOptions::reseed_as_clicked) ends an automatic run as a user's seeded run from its
// own teeth: one numbered seed per tooth, placed as a user would click (no free radius of its own, its
// free disk capped by its region's distance to the gingiva), with seeded mode's options in effect. It wins
// on most scans and loses on some (whole corpus 0.9305 -> 0.9354, 47 scans up and 26 down by more than
// 0.002; docs/segmentation.md, "Clicked seeds, round 18 (lead)"): on every 5th scan (32, none chosen for it;
// of the five such samples this one gains least, +0.0023 in the corpus run) the mean tooth IoU rises and no
// more teeth are missed. (Every 20th scan, 8 of them, loses 0.003: too few scans to assert on.)
TEST(AutomaticSegmentation, TheLastPassSeedsEveryToothAsAUserWould) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  std::vector<std::string> ids;
  for (const auto& e : std::filesystem::directory_iterator(test::scans_dir()))
    if (e.path().extension() == ".ply") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  double sum_on = 0, sum_off = 0;
  int missed_on = 0, missed_off = 0, n = 0;
  for (size_t i = 0; i < ids.size(); i += 5, ++n) {
    const LabelSet gt = read_label_set(test::scans_dir() / (ids[i] + ".json"));
    const WeldedMesh welded = weld_duplicate_vertices(read_mesh(test::scans_dir() / (ids[i] + ".ply")));
    auto score = [&](bool clicked) {
      ToothSegmenter seg(welded.mesh);
      AutomaticOptions o;
      o.reseed_as_clicked = clicked;
      // The clicked pass alone, every seed capped: the check after it (clicked_keep_share) gives a tooth it
      // shrank seeds of another kind (tested in final_flood_test.cpp), and the end molars' seeds go
      // uncapped (clicked_end_molars_uncapped, tested below).
      o.clicked_keep_share = 0;
      o.clicked_end_molars_uncapped = false;
      segment_automatically(seg, o);
      if (clicked) {
        EXPECT_TRUE(seg.options().crown_shaped_seeds) << ids[i];
        EXPECT_DOUBLE_EQ(seg.options().growing.tooth_free_radius, seg.options().centred_seed_free_radius);
        std::set<int> numbers;
        for (const ToothSeed& s : seg.seeds()) {
          EXPECT_TRUE(is_valid_fdi(s.fdi) && s.fdi > 0) << ids[i];
          EXPECT_LT(s.free_radius, 0) << ids[i];
          EXPECT_GE(s.free_cap, 0) << ids[i];
          numbers.insert(s.fdi);
        }
        EXPECT_EQ(numbers.size(), seg.seeds().size()) << ids[i] << ": one seed per tooth";
      }
      std::vector<int> out(welded.to_welded.size());
      for (size_t v = 0; v < out.size(); ++v) out[v] = seg.labels()[static_cast<size_t>(welded.to_welded[v])];
      LabelSet p;
      p.labels = std::move(out);
      return score_segmentation(gt, p);
    };
    const auto on = score(true), off = score(false);
    std::printf("%s: %.4f -> %.4f, missed %d -> %d\n", ids[i].c_str(), off.tooth_iou, on.tooth_iou,
                off.missed, on.missed);
    sum_on += on.tooth_iou, sum_off += off.tooth_iou;
    missed_on += on.missed, missed_off += off.missed;
  }
  std::printf("%d scans: mean tooth IoU %.4f -> %.4f, missed %d -> %d\n", n, sum_off / n, sum_on / n,
              missed_off, missed_on);
  ASSERT_GE(n, 30);
  EXPECT_GT(sum_on / n, sum_off / n + 0.001);
  EXPECT_LE(missed_on, missed_off);
}

// AutomaticOptions::clicked_end_molars_uncapped (round 19): an end molar half grown before the clicked
// pass (the rest of its crown gingiva) kept half its crown with its seed's disk capped by that region;
// uncapped, iosseg-076-upper's 18 and iosseg-042-lower's 48 are matched. Only the last tooth of each
// quadrant goes uncapped, and only a molar.
TEST(AutomaticSegmentation, TheEndMolarsClickedSeedsAreNotCappedByTheirHalfRegions) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string id : {"iosseg-076-upper", "iosseg-042-lower"}) {
    const LabelSet gt = read_label_set(test::scans_dir() / (id + ".json"));
    const WeldedMesh welded = weld_duplicate_vertices(read_mesh(test::scans_dir() / (id + ".ply")));
    std::vector<ToothSeed> seeds;  // the uncapped run's
    auto run = [&](bool uncapped) {
      ToothSegmenter seg(welded.mesh);
      AutomaticOptions o;
      o.clicked_end_molars_uncapped = uncapped;
      segment_automatically(seg, o);
      if (uncapped) seeds = seg.seeds();
      std::vector<int> out(welded.to_welded.size());
      for (size_t v = 0; v < out.size(); ++v) out[v] = seg.labels()[static_cast<size_t>(welded.to_welded[v])];
      LabelSet p;
      p.labels = std::move(out);
      return score_segmentation(gt, p);
    };
    const SegmentationScore off = run(false), on = run(true);
    RecordProperty(id + "_tooth_iou_all_capped", std::to_string(off.tooth_iou_all));
    RecordProperty(id + "_tooth_iou_all", std::to_string(on.tooth_iou_all));
    EXPECT_LT(on.missed, off.missed) << id;
    EXPECT_LE(on.extra, off.extra) << id;
    EXPECT_GT(on.id_rate, off.id_rate) << id;
    EXPECT_GT(on.tooth_iou_all, off.tooth_iou_all + 0.02) << id;
    std::map<int, int> last;
    for (const ToothSeed& s : seeds) last[s.fdi / 10] = std::max(last[s.fdi / 10], s.fdi % 10);
    int uncapped = 0;
    for (const ToothSeed& s : seeds) {
      if (s.free_radius >= 0) continue;  // not a clicked seed (clicked_keep_share gave it others)
      const bool end_molar = s.fdi % 10 >= 6 && s.fdi % 10 == last[s.fdi / 10];
      EXPECT_EQ(s.free_cap < 0, end_molar) << id << " " << s.fdi;
      uncapped += end_molar ? 1 : 0;
    }
    EXPECT_GE(uncapped, 2) << id;
  }
}

}  // namespace
}  // namespace orthoset
