#include "orthoset/segmentation/segmentation_metrics.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

LabelSet labels_of(std::vector<int> l) {
  LabelSet s;
  s.labels = std::move(l);
  return s;
}

TEST(Hungarian, FindsTheMinimumCostAssignment) {
  const auto p = hungarian_assignment({{4, 1, 3}, {2, 0, 5}, {3, 2, 2}});
  ASSERT_EQ(p.size(), 3u);
  double cost = 0;
  const std::vector<std::vector<double>> c{{4, 1, 3}, {2, 0, 5}, {3, 2, 2}};
  for (auto [r, k] : p) cost += c[static_cast<size_t>(r)][static_cast<size_t>(k)];
  EXPECT_EQ(cost, 5.0);  // 1 + 2 + 2
}

TEST(Hungarian, RectangularBothWays) {
  EXPECT_EQ(hungarian_assignment({{1, 0, 5}}), (std::vector<std::pair<int, int>>{{0, 1}}));
  EXPECT_EQ(hungarian_assignment({{1}, {0}, {5}}), (std::vector<std::pair<int, int>>{{1, 0}}));
}

TEST(SegmentationMetrics, IdentityIsPerfect) {
  const LabelSet gt = labels_of({0, 0, 11, 11, 12, 12, 21, 0});
  const auto r = score_segmentation(gt, gt);
  EXPECT_EQ(r.acc, 1.0);
  EXPECT_EQ(r.tooth_iou, 1.0);
  EXPECT_EQ(r.id_rate, 1.0);
  EXPECT_EQ(r.tsa, 1.0);
  EXPECT_EQ(r.missed, 0);
  EXPECT_EQ(r.extra, 0);
}

TEST(SegmentationMetrics, HandComputedCase) {
  // GT: tooth 11 = {2,3,4}, tooth 12 = {5,6}. Pred: 11 = {3,4}, 13 = {5,6,7}, 0 elsewhere.
  const LabelSet gt = labels_of({0, 0, 11, 11, 11, 12, 12, 0});
  const LabelSet pr = labels_of({0, 0, 0, 11, 11, 13, 13, 13});
  const auto r = score_segmentation(gt, pr);
  EXPECT_DOUBLE_EQ(r.acc, 4.0 / 8.0);         // 0,1,3,4
  EXPECT_DOUBLE_EQ(r.binary_iou, 4.0 / 6.0);  // |{3,4,5,6}| / |{2..7}|
  EXPECT_DOUBLE_EQ(r.tooth_iou, (2.0 / 3.0 + 2.0 / 3.0) / 2);
  EXPECT_DOUBLE_EQ(r.id_rate, 0.5);  // 12 matched to 13
  ASSERT_EQ(r.wrong_id.size(), 1u);
  EXPECT_EQ(r.wrong_id[0], "12->13");
  // F1: 11: tp 2 fn 1 -> 0.8; 12: tp 0 fn 2 -> 0; 13: fp 3 -> 0.
  EXPECT_DOUBLE_EQ(r.tsa, 0.8 / 3);
}

TEST(SegmentationMetrics, ToothTypeGroundTruthComparesPositions) {
  LabelSet gt = labels_of({0, 1, 1, 1, 0});
  gt.tooth_type = true;
  const auto r = score_segmentation(gt, labels_of({0, 21, 21, 11, 0}));
  EXPECT_EQ(r.n_pred_teeth, 2);  // 11 and 21 stay two teeth
  EXPECT_DOUBLE_EQ(r.acc, 1.0);
}

TEST(SegmentationMetrics, ReadsEveryFormAndRejectsBadOnes) {
  const auto dir = test::temp_dir("seg_metrics_read");
  std::ofstream(dir / "a.json") << R"({"labels": [0, 11, 11], "instances": [0, 1, 1]})";
  std::ofstream(dir / "b.json") << "[0, 11, 12]";
  std::ofstream(dir / "c.txt") << "0 11\n12\n";
  std::ofstream(dir / "bad.json") << R"({"labels": [0, 1.5]})";
  std::ofstream(dir / "short.json") << R"({"labels": [0, 11], "instances": [0]})";
  EXPECT_EQ(read_label_set(dir / "a.json").instances->size(), 3u);
  EXPECT_EQ(read_label_set(dir / "b.json").labels, (std::vector<int>{0, 11, 12}));
  EXPECT_EQ(read_label_set(dir / "c.txt").labels, (std::vector<int>{0, 11, 12}));
  EXPECT_THROW(read_label_set(dir / "bad.json"), FormatError);
  EXPECT_THROW(read_label_set(dir / "short.json"), FormatError);
  EXPECT_THROW(read_label_set(dir / "a.json", 5), FormatError);
  try {
    read_label_set(dir / "bad.json");
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
  }
}

// A label beyond int's range is an error naming the file, not a label wrapped into an FDI number
// (4294967307 read as an int was 11: found by fuzz/label_set_fuzz.cpp's regression seed).
TEST(SegmentationMetrics, ALabelOutOfRangeIsAnErrorNotAWrappedNumber) {
  for (const auto& [name, text] :
       {std::pair{"wrap.json", "[0, 4294967307, 11]"}, std::pair{"wrap.txt", "0 11 99999999999 12"}}) {
    try {
      parse_label_set(text, name);
      FAIL() << name << ": no error";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse_label_set("[0, 11, 2147483647]", "max.json").labels.back(), 2147483647);
}

// The reference script and this implementation give the same numbers on real scans and perturbations.
TEST(SegmentationMetrics, MatchesReferenceScriptOnRealScans) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto script = test::shared_dir() / "tools" / "segmetrics.py";
  if (!std::filesystem::exists(script) || test::run_command("python3 --version") != 0)
    GTEST_SKIP() << "no python3";
  const auto dir = test::temp_dir("seg_metrics_ref");
  for (const std::string id : {"t3ds-013H18FF-upper", "alsh-001C-upper"}) {
    const auto gt_path = test::scans_dir() / (id + ".json");
    const LabelSet gt = read_label_set(gt_path);
    const Mesh mesh = read_mesh(test::scans_dir() / (id + ".ply"));
    const MeshTopology topo(mesh);
    const auto& G = gt.labels;
    std::vector<std::vector<int>> preds;
    std::vector<int> grow = G, shrink = G, swap = G, merged = G, shifted = G, mixed = G;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const auto vi = static_cast<size_t>(v);
      for (int w : topo.vertex_neighbors(v)) {
        if (G[vi] == 0 && G[static_cast<size_t>(w)] != 0) grow[vi] = G[static_cast<size_t>(w)];
        if (G[vi] != 0 && G[static_cast<size_t>(w)] != G[vi]) shrink[vi] = 0;
      }
      if (G[vi]) swap[vi] = (G[vi] / 10 % 2 ? G[vi] + 10 : G[vi] - 10);
      if (G[vi] == 12) merged[vi] = 11;
      if (G[vi] && v % 7 == 0) mixed[vi] = 48;               // speckled hallucinated label
      if (G[vi] && G[vi] % 10 > 3) shifted[vi] = G[vi] - 1;  // numbering shifted by one (ties in majority)
    }
    preds = {grow, shrink, swap, merged, shifted, mixed, std::vector<int>(G.size(), 0)};
    for (size_t k = 0; k < preds.size(); ++k) {
      const auto pred_path = dir / (id + "-" + std::to_string(k) + ".json");
      std::ofstream(pred_path) << nlohmann::json(preds[k]).dump();
      const auto json_out = dir / "ref.json";
      const std::string cmd = "python3 '" + script.string() + "' '" + gt_path.string() + "' '" +
                              pred_path.string() + "' --quiet --json '" + json_out.string() + "'";
      ASSERT_EQ(test::run_command(cmd), 0) << cmd;
      std::ifstream in(json_out);
      const auto ref = nlohmann::json::parse(in)["per_scan"][id];
      const auto ours = score_segmentation(gt, read_label_set(pred_path), {}, &mesh.positions);
      const std::string what = id + " perturbation " + std::to_string(k);
      EXPECT_NEAR(ours.acc, ref["acc"].get<double>(), 1e-12) << what;
      EXPECT_NEAR(ours.binary_iou, ref["binary_iou"].get<double>(), 1e-12) << what;
      EXPECT_NEAR(ours.tooth_iou, ref["tooth_iou"].get<double>(), 1e-12) << what;
      EXPECT_NEAR(ours.tooth_iou_all, ref["tooth_iou_all"].get<double>(), 1e-12) << what;
      EXPECT_NEAR(ours.id_rate, ref["id_rate"].get<double>(), 1e-12) << what;
      EXPECT_NEAR(ours.tsa, ref["tsa"].get<double>(), 1e-12) << what;
      EXPECT_NEAR(ours.tsa_official, ref["tsa_official"].get<double>(), 1e-12) << what;
      EXPECT_EQ(ours.missed, ref["missed"].get<int>()) << what;
      EXPECT_EQ(ours.extra, ref["extra"].get<int>()) << what;
      EXPECT_EQ(ours.wrong_id, ref["wrong_id"].get<std::vector<std::string>>()) << what;
      EXPECT_EQ(ours.missed_teeth, ref["missed_teeth"].get<std::vector<int>>()) << what;
      if (ref.contains("tla_official")) {
        EXPECT_NEAR(ours.tla_official, ref["tla_official"].get<double>(), 1e-9) << what;
        EXPECT_NEAR(ours.tir_official, ref["tir_official"].get<double>(), 1e-12) << what;
      }
    }
  }
}

}  // namespace
}  // namespace orthoset
