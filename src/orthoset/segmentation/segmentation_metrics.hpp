// Tooth-segmentation metrics: predicted per-vertex labels against ground truth.
//
// The definitions are those of ../shared/tools/segmetrics.py (the reference implementation) and this
// code reproduces its numbers exactly, including its tie rules (tested against the script):
//   acc            |{v : p(v) = g(v)}| / |V| (gum is a class).
//   binary_iou     tooth-vs-gum IoU |G & P| / |G | P| (1 when both are empty).
//   teeth          GT teeth = groups of equal GT instance id > 0 (of equal label when there are no or only
//                  zero instances); predicted teeth likewise from the prediction's instances or labels.
//   matching       IoU(t, u) for every GT tooth t and predicted tooth u; a one-to-one assignment that
//                  maximises the summed IoU (Hungarian, the reference's exact algorithm so that ties resolve
//                  the same way); an assigned pair with IoU >= iou_threshold is a match.
//   tooth_iou      mean IoU over matched pairs; tooth_iou_all: summed matched IoU / number of GT teeth.
//   missed/extra   GT teeth without a match / predicted teeth without a match.
//   id_rate        GT teeth whose matched predicted tooth has the same FDI number (majority label over the
//                  tooth's vertices, the smallest label on a tie) / number of GT teeth.
//   tsa            macro F1 over every tooth label c != 0 in GT or prediction, F1 = 2TP / (2TP + FP + FN).
//   tsa_official   3DTeethSeg'22 evaluation.py TSA (binary tooth/gum accuracy after mixed instances -> gum).
//   tla_official / tir_official   the challenge's centroid metrics (only when the vertices are given).
// Ground truth with "tooth_type" (0..8) instead of "labels" compares predicted FDI p as p % 10.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// Per-vertex labels as the metrics read them.
struct LabelSet {
  std::vector<int> labels;                    ///< FDI per vertex (or tooth type 0..8 when tooth_type)
  std::optional<std::vector<int>> instances;  ///< tooth instance per vertex, when the file has them
  bool tooth_type = false;                    ///< the file held "tooth_type" instead of "labels"
};

/// Reads a label file the way segmetrics.py does: a Teeth3DS JSON object ("labels" or "tooth_type",
/// optional "instances"), a plain JSON list of labels, or (.txt) whitespace-separated integers.
/// `expected_count` >= 0 checks the length. Throws FormatError naming the file, IoError if unreadable.
/// Integers outside int's range are a FormatError too. Fuzzed: fuzz/label_set_fuzz.cpp.
LabelSet read_label_set(const std::filesystem::path& path, int expected_count = -1);
/// The same from memory; `path` names the source and its extension picks the form (.txt or JSON).
LabelSet parse_label_set(const std::string& text, const std::filesystem::path& path, int expected_count = -1);
/// True when the file is a JSON object with "labels" or "tooth_type" (folder mode skips others).
bool is_label_file(const std::filesystem::path& path);

struct MetricOptions {
  double iou_threshold = 0.5;  ///< IoU at or above which an assigned pair is a match
};

struct SegmentationScore {
  double acc = 0, binary_iou = 0, tooth_iou = 0, tooth_iou_all = 0, id_rate = 0, tsa = 0, tsa_official = 0;
  int n_gt_teeth = 0, n_pred_teeth = 0, matched = 0, missed = 0, extra = 0;
  std::vector<std::string> wrong_id;  ///< "gt->pred" FDI pairs of matched teeth with another number
  std::vector<int> missed_teeth;      ///< FDI of GT teeth without a match
  bool has_centroid_metrics = false;
  double tla_official = 0, tir_official = 0;
};

/// Scores `pred` against `gt` (same vertex count, else InvalidInput). `vertices` (the GT mesh's
/// positions, mm) enables the centroid metrics. Cost: O(V + T^3) for T teeth.
SegmentationScore score_segmentation(const LabelSet& gt, const LabelSet& pred,
                                     const MetricOptions& options = {},
                                     const std::vector<Vec3>* vertices = nullptr);

/// Mean over scans (plain means; missed and extra are summed).
struct ScoreSummary {
  int n_scans = 0;
  double acc = 0, binary_iou = 0, tooth_iou = 0, tooth_iou_all = 0, id_rate = 0, tsa = 0, tsa_official = 0;
  int missed = 0, extra = 0;
  bool has_centroid_metrics = false;  ///< every scan had them
  double tla_official = 0, tir_official = 0;
};
ScoreSummary summarize(const std::map<std::string, SegmentationScore>& per_scan);

/// The reference's one-line texts (same fields, same %.4f format).
std::string format_score_line(const std::string& name, const SegmentationScore& s);
std::string format_summary_line(const ScoreSummary& s);

/// Minimum-cost assignment of an n x m matrix (row-major), the reference's Hungarian algorithm verbatim;
/// returns min(n, m) (row, column) pairs sorted by row.
std::vector<std::pair<int, int>> hungarian_assignment(const std::vector<std::vector<double>>& cost);

}  // namespace orthoset
