// orthoset eval-seg: segmentation metrics of predicted labels against ground truth (docs/segmentation.md).
#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"

namespace orthoset::cli {
namespace fs = std::filesystem;
namespace {

struct EvalArgs {
  std::string pred, gt, dir, gt_dir, json_out;
  double iou_thr = 0.5;
  bool skip_missing = false, no_mesh = false, quiet = false;
};

std::optional<std::vector<Vec3>> gt_vertices(const fs::path& gt_path, size_t n) {
  if (gt_path.extension() != ".json") return std::nullopt;
  fs::path ply = gt_path;
  ply.replace_extension(".ply");
  if (!fs::exists(ply)) return std::nullopt;
  Mesh mesh = read_mesh(ply);
  if (mesh.positions.size() != n)
    throw InvalidInput(
        fmt::format("{}: mesh has {} vertices, labels {}", ply.string(), mesh.positions.size(), n));
  return std::move(mesh.positions);
}

SegmentationScore evaluate_pair(const fs::path& gt_path, const fs::path& pred_path, const EvalArgs& a) {
  const LabelSet gt = read_label_set(gt_path);
  const LabelSet pred = read_label_set(pred_path, static_cast<int>(gt.labels.size()));
  std::optional<std::vector<Vec3>> verts;
  if (!a.no_mesh) verts = gt_vertices(gt_path, gt.labels.size());
  return score_segmentation(gt, pred, {a.iou_thr}, verts ? &*verts : nullptr);
}

nlohmann::json to_json(const SegmentationScore& r) {
  nlohmann::json j = {{"acc", r.acc},
                      {"binary_iou", r.binary_iou},
                      {"n_gt_teeth", r.n_gt_teeth},
                      {"n_pred_teeth", r.n_pred_teeth},
                      {"matched", r.matched},
                      {"missed", r.missed},
                      {"extra", r.extra},
                      {"tooth_iou", r.tooth_iou},
                      {"tooth_iou_all", r.tooth_iou_all},
                      {"id_rate", r.id_rate},
                      {"wrong_id", r.wrong_id},
                      {"missed_teeth", r.missed_teeth},
                      {"tsa", r.tsa},
                      {"tsa_official", r.tsa_official}};
  if (r.has_centroid_metrics) j["tla_official"] = r.tla_official, j["tir_official"] = r.tir_official;
  return j;
}

void run_eval(const EvalArgs& a) {
  std::map<std::string, SegmentationScore> results;
  fs::path pred = a.dir.empty() ? fs::path(a.pred) : fs::path(a.dir);
  fs::path gt = a.dir.empty() ? fs::path(a.gt) : fs::path(a.gt_dir);
  if (gt.empty() || pred.empty())
    throw InvalidInput("eval-seg needs PRED and GT (files or folders), or --dir and --gt");
  if (fs::is_directory(gt)) {
    if (!fs::is_directory(pred))
      throw InvalidInput(gt.string() + " is a folder but " + pred.string() + " is not");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(gt))
      if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end(),
              [](const fs::path& x, const fs::path& y) { return x.string() < y.string(); });
    std::vector<std::string> missing;
    for (const auto& g : files) {
      if (!is_label_file(g)) continue;
      const std::string name = g.stem().string();
      std::optional<fs::path> p;
      for (const auto& c : {pred / (name + ".json"), pred / (name + ".pred.json"), pred / (name + ".txt")})
        if (fs::exists(c)) {
          p = c;
          break;
        }
      if (!p) {
        missing.push_back(name);
        if (a.skip_missing) continue;
        const LabelSet gtl = read_label_set(g);
        LabelSet none;
        none.labels.assign(gtl.labels.size(), 0);
        results[name] = score_segmentation(gtl, none, {a.iou_thr});
      } else {
        results[name] = evaluate_pair(g, *p, a);
      }
      if (!a.quiet) fmt::print("{}\n", format_score_line(name, results[name]));
      std::fflush(stdout);
    }
    if (!missing.empty()) {
      std::string list;
      for (const auto& m : missing) {
        if (!list.empty()) list.push_back(' ');
        list.append(m);
      }
      fmt::print("no prediction for {} scans{}: {}\n", missing.size(),
                 a.skip_missing ? " (skipped)" : " (scored as all-gingiva)", list);
    }
  } else {
    const std::string name = gt.extension() == ".json" ? gt.stem().string() : gt.filename().string();
    results[name] = evaluate_pair(gt, pred, a);
    if (!a.quiet) fmt::print("{}\n", format_score_line(name, results[name]));
  }
  const ScoreSummary m = summarize(results);
  const std::string line = format_summary_line(m);
  if (!a.json_out.empty()) {
    nlohmann::json j;
    for (const auto& [name, r] : results) j["per_scan"][name] = to_json(r);
    j["mean"] = {{"acc", m.acc},
                 {"binary_iou", m.binary_iou},
                 {"tooth_iou", m.tooth_iou},
                 {"tooth_iou_all", m.tooth_iou_all},
                 {"id_rate", m.id_rate},
                 {"tsa", m.tsa},
                 {"tsa_official", m.tsa_official},
                 {"missed", m.missed},
                 {"extra", m.extra}};
    if (m.has_centroid_metrics)
      j["mean"]["tla_official"] = m.tla_official, j["mean"]["tir_official"] = m.tir_official;
    j["summary"] = line;
    j["iou_thr"] = a.iou_thr;
    const fs::path out(a.json_out);
    fs::path tmp = out;
    tmp += ".tmp";
    {
      std::ofstream f(tmp);
      if (!f) throw IoError(tmp, "cannot write the metrics file");
      f << j.dump(1) << '\n';
      if (!f) throw IoError(tmp, "cannot write the metrics file");
    }
    fs::rename(tmp, out);
  }
  fmt::print("{}\n", line);
}

}  // namespace

void add_eval_seg_command(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval-seg",
                                 "Score predicted tooth labels against ground truth (accuracy, tooth IoU, "
                                 "missed/extra, FDI id rate, TSA); "
                                 "same numbers as shared/tools/segmetrics.py");
  cmd->add_option("pred", a->pred,
                  "predicted labels: Teeth3DS JSON, JSON list or .txt (or a folder of them)");
  cmd->add_option("gt", a->gt,
                  "ground-truth Teeth3DS JSON (or a folder); <ID>.ply next to it adds centroid metrics");
  cmd->add_option("--dir", a->dir, "folder of predictions <ID>.json / <ID>.pred.json / <ID>.txt (with --gt)");
  cmd->add_option("--gt", a->gt_dir, "ground-truth folder for --dir");
  cmd->add_option("--iou-thr", a->iou_thr, "instance match threshold")->capture_default_str();
  cmd->add_option("--json", a->json_out, "write every per-scan number and the means to this file");
  cmd->add_flag("--skip-missing", a->skip_missing, "folder mode: ignore scans without a prediction");
  cmd->add_flag("--no-mesh", a->no_mesh, "do not read the meshes (no tla/tir_official)");
  cmd->add_flag("--quiet", a->quiet, "summary line only");
  cmd->callback([a] { run_eval(*a); });
}

}  // namespace orthoset::cli
