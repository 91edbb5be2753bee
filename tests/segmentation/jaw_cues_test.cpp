// The jaw cues of the front teeth (jaw_cues.hpp) and the jaw they decide together with the palate, the
// widths and the occlusal bend (auto_seeding.hpp).
#include "orthoset/segmentation/jaw_cues.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <set>
#include <tuple>

#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/segmentation/auto_seeding.hpp"
#include "orthoset/segmentation/tooth_segmenter.hpp"
#include "orthoset/segmentation/welding.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

// Crown pieces along the arch, one per tooth, with the mean mesio-distal widths of a jaw's teeth 1..5 on
// both sides of `midline` (arch_partition.cpp's tables).
std::vector<FrontPiece> front_of(const std::vector<double>& widths, double midline) {
  std::vector<FrontPiece> out;
  for (int side : {-1, 1}) {
    double s = 0;
    for (double w : widths) {
      out.push_back({midline + side * (s + w / 2), w - 0.6, 0.0, 0.5});  // pieces a little narrower
      s += w;
    }
  }
  return out;
}

TEST(JawCues, LowerIncisorsAreNarrowFrontPiecesAndUpperOnesAreNot) {
  const std::vector<double> lower = {5.4, 5.9, 6.9, 7.0, 7.1}, upper = {8.6, 6.6, 7.6, 7.0, 6.6};
  for (double midline : {0.0, -17.0, 42.5}) {  // the count follows the midline, not the frame's origin
    EXPECT_EQ(front_narrow_pieces(front_of(lower, midline), midline), 4) << midline;
    EXPECT_EQ(front_narrow_pieces(front_of(upper, midline), midline), 0) << midline;
  }
  // Pieces below the crowns (papillae) or off the crown curve (palatal folds) do not count.
  std::vector<FrontPiece> low = front_of(lower, 0), off = low;
  for (auto& p : low) p.top = -3;
  for (auto& p : off) p.offset = -7;
  EXPECT_EQ(front_narrow_pieces(low, 0), 0);
  EXPECT_EQ(front_narrow_pieces(off, 0), 0);
}

TEST(JawCues, QuantileExtentLeavesTheTailsOut) {
  std::vector<double> s, a;
  for (int i = 0; i <= 100; ++i) s.push_back(0.1 * i), a.push_back(1.0);
  s.push_back(30.0), a.push_back(0.5);  // a thin strand far along the arch
  const double w = quantile_extent(s, a, 0.05, 0.95);
  EXPECT_NEAR(w, 9.0, 0.15);
  EXPECT_NEAR(quantile_extent(s, a, 0.0, 1.0), 30.0, 1e-9);
  EXPECT_EQ(quantile_extent({}, {}, 0.05, 0.95), 0.0);
}

// A point strip along a crown curve whose height is `h(s)`: the profile reads the heights per span.
TEST(JawCues, IncisalProfileReadsAShortLateralSpanInAnyFrame) {
  ArchFrame frame;
  std::vector<Vec3> pts;
  std::vector<double> wts;
  for (double x = -40; x <= 40; x += 2) pts.push_back({x, -0.006 * x * x, 0}), wts.push_back(1);
  const CrownCurve curve = fit_crown_curve(frame, pts, wts);
  auto height = [](double s) { return std::abs(s) >= 6 && std::abs(s) < 12 ? -1.0 : 0.0; };
  Mesh strip;
  for (double x = -35; x <= 35; x += 0.05)
    for (double off : {-1.0, 0.0, 1.0}) {
      const Vec3 p(x, curve.y(x), 0);
      const Vec3 n = Vec3(-curve.dy(x), 1, 0).normalized();
      strip.positions.push_back(p + off * n + height(curve.locate(p).first) * Vec3::UnitZ());
    }
  const std::array<double, 3> prof = incisal_profile(strip, curve, 0.0);
  EXPECT_NEAR(prof[0], 0.0, 0.05);
  EXPECT_NEAR(prof[1], -1.0, 0.05);
  EXPECT_NEAR(prof[2], 0.0, 0.05);
  // The same strip and curve moved rigidly give the same profile.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vec3(0.2, -0.9, 0.4).normalized()).toRotationMatrix();
  const Vec3 t(12, -7, 30);
  Mesh moved = strip;
  for (auto& p : moved.positions) p = Vec3(R * p) + t;
  ArchFrame mf = frame;
  mf.origin = R * frame.origin + t, mf.occlusal = R * frame.occlusal, mf.anterior = R * frame.anterior;
  mf.lateral = R * frame.lateral;
  std::vector<Vec3> mpts;
  for (const Vec3& p : pts) mpts.push_back(R * p + t);
  const std::array<double, 3> mprof = incisal_profile(moved, fit_crown_curve(mf, mpts, wts), 0.0);
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(mprof[k], prof[k], 1e-6) << k;
}

// Synthetic arches of both jaws, moved and mirrored: the jaw and the cues do not depend on the frame.
TEST(JawCues, DecideTheJawOfSyntheticArchesOfBothJawsInAnyFrame) {
  for (const auto& [jaw, seed, closed] :
       {std::tuple{Jaw::kUpper, 1, false}, std::tuple{Jaw::kLower, 2, true},
        std::tuple{Jaw::kLower, 3, false}, std::tuple{Jaw::kUpper, 4, true}}) {
    const SynthArch arch = test::synthetic_arch(jaw, seed, closed, 12000);
    std::vector<std::tuple<int, double, double>> cues;
    for (int motion = 0; motion < 3; ++motion) {
      Mesh m = weld_duplicate_vertices(arch.mesh).mesh;
      if (motion == 1) {
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(-2.2, Vec3(0.4, 0.7, -0.6).normalized()).toRotationMatrix();
        for (auto& p : m.positions) p = Vec3(R * p) + Vec3(15, -40, 22);
      } else if (motion == 2) {  // the other side's anatomy
        for (auto& p : m.positions) p.x() = -p.x();
        for (auto& f : m.faces) std::swap(f[1], f[2]);
      }
      ToothSegmenter seg(m);
      const AutoSeeds found = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature());
      EXPECT_EQ(found.jaw, jaw) << seed << " motion " << motion << " score " << found.jaw_score;
      cues.emplace_back(found.front_narrow, found.incisal_profile[1], found.jaw_score);
    }
    for (int motion = 1; motion < 3; ++motion) {
      EXPECT_EQ(std::get<0>(cues[static_cast<size_t>(motion)]), std::get<0>(cues[0]))
          << seed << " " << motion;
      EXPECT_NEAR(std::get<1>(cues[static_cast<size_t>(motion)]), std::get<1>(cues[0]), 0.3) << seed;
    }
  }
}

// Real scans: the jaw of every 4th labelled scan (40, of all three sources) and of five scans the palate,
// width and bend cues alone got wrong (three uppers whose palate was trimmed away, two lowers with the
// floor of the mouth scanned behind the teeth).
TEST(JawCues, DecideTheJawOfRealScans) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  std::vector<std::string> ids;
  for (const auto& e : std::filesystem::directory_iterator(test::scans_dir()))
    if (e.path().extension() == ".json") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  std::vector<std::string> sample;
  for (size_t i = 0; i < ids.size(); i += 4) sample.push_back(ids[i]);
  ASSERT_GE(sample.size(), 30u);
  const std::set<std::string> hard = {"alsh-012C-upper", "alsh-021C-upper", "alsh-024C-upper",
                                      "iosseg-009-lower", "iosseg-069-lower"};
  for (const auto& h : hard)
    if (std::find(sample.begin(), sample.end(), h) == sample.end()) sample.push_back(h);
  int wrong = 0;
  for (const std::string& id : sample) {
    const Jaw truth = read_labels(test::scans_dir() / (id + ".json")).jaw;
    ToothSegmenter seg(weld_duplicate_vertices(read_mesh(test::scans_dir() / (id + ".ply"))).mesh);
    const AutoSeeds found = find_tooth_seeds(seg.mesh(), seg.topology(), seg.curvature());
    wrong += found.jaw != truth;
    if (hard.count(id)) {
      EXPECT_EQ(found.jaw, truth) << id << " score " << found.jaw_score;
    }
  }
  // Measured: 1 of 45 wrong (t3ds-01A6HAN6-upper, a plaster model whose widths and profile say lower).
  EXPECT_LE(wrong, 1) << "of " << sample.size();
}

}  // namespace
}  // namespace orthoset
