// orthoset segment: crown segmentation of a scanned arch (automatic, or from seeds and paint strokes).
#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "commands.hpp"
#include "orthoset/caseio/case.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/segmentation/automatic_segmentation.hpp"
#include "orthoset/segmentation/seeds_from_labels.hpp"
#include "orthoset/segmentation/segmentation_io.hpp"
#include "orthoset/segmentation/welding.hpp"

namespace orthoset::cli {
namespace fs = std::filesystem;
namespace {

struct SegmentArgs {
  std::string scan, out, seeds, seed_labels, paint, labels, jaw = "auto";
  bool json = false;
};

Jaw parse_jaw(const std::string& s) {
  if (s == "upper") return Jaw::kUpper;
  if (s == "lower") return Jaw::kLower;
  if (s == "auto") return Jaw::kUnknown;
  throw InvalidInput("--jaw must be upper, lower or auto, not \"" + s + "\"");
}

const char* jaw_name(Jaw j) {
  return j == Jaw::kUpper ? "upper" : (j == Jaw::kLower ? "lower" : "unknown");
}

// The jaw of a seeded segmentation without --jaw: the quadrants of its numbered seeds (1, 2, 5, 6 upper).
Jaw jaw_of_seeds(const std::vector<ToothSeed>& seeds) {
  int upper = 0, lower = 0;
  for (const auto& s : seeds) {
    const int q = s.fdi / 10;
    if (q == 1 || q == 2 || q == 5 || q == 6) ++upper;
    if (q == 3 || q == 4 || q == 7 || q == 8) ++lower;
  }
  if (upper == lower) return Jaw::kUnknown;
  return upper > lower ? Jaw::kUpper : Jaw::kLower;
}

// Stores the scan (as read), its labels and the segmentation record (seeds on the scan's own vertex
// numbers) as the upper or lower arch of the case folder `a.out`, keeping whatever else the case holds.
// An existing case that cannot be loaded is left untouched (CaseError from load_case/save_case).
void save_into_case(const SegmentArgs& a, const Mesh& scan, const ToothLabels& labels, SegmentationRecord rec,
                    const WeldedMesh& welded) {
  if (rec.jaw == Jaw::kUnknown)
    throw InvalidInput(
        fmt::format("{}: cannot tell whether the scan is an upper or a lower arch; pass --jaw "
                    "upper or --jaw lower to store it in the case {}",
                    a.scan, a.out));
  const fs::path folder = a.out;
  Case c;
  if (fs::exists(folder / kCaseManifestName)) {
    c = load_case(folder);
  } else {
    c.name = fs::path(a.scan).stem().string();
  }
  std::vector<int> original(welded.mesh.positions.size(), -1);
  for (size_t v = 0; v < welded.to_welded.size(); ++v) {
    int& o = original[static_cast<size_t>(welded.to_welded[v])];
    if (o < 0) o = static_cast<int>(v);
  }
  for (auto& s : rec.seeds) s.vertex = original[static_cast<size_t>(s.vertex)];
  const std::string jaw = jaw_name(rec.jaw);
  ArchData arch;
  arch.scan = scan;
  arch.labels = labels;
  (rec.jaw == Jaw::kUpper ? c.upper : c.lower) = std::move(arch);
  c.documents["segmentation_" + jaw] = segmentation_record_json(rec, scan);
  save_case(c, folder);
}

void run_segment(const SegmentArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  Mesh mesh = read_mesh(a.scan);
  const Jaw jaw_flag = parse_jaw(a.jaw);
  SegmentationOptions options;
  const bool tty = isatty(fileno(stderr)) && !a.json;
  if (tty)
    options.progress = [](double f, std::string_view stage) {
      fmt::print(stderr, "\r[{:<30}] {:3.0f}% {:<16}", std::string(static_cast<size_t>(f * 30), '#'), f * 100,
                 stage);
    };
  std::vector<ToothSeed> seeds;
  if (!a.seeds.empty()) seeds = read_seeds(a.seeds, mesh);
  if (!a.seed_labels.empty()) {
    // Evaluation: one seed per labelled tooth at its crown's most central vertex, numbered as labelled.
    const ToothLabels gt = read_labels(a.seed_labels);
    check_labels_match(gt, mesh, a.seed_labels, a.scan);
    for (const auto& s : seeds_from_labels(mesh, gt.labels)) seeds.push_back({s.vertex, s.label});
  }
  std::vector<PaintStroke> strokes;
  if (!a.paint.empty()) strokes = read_strokes(a.paint);
  // Seams (vertices at identical positions) would cut the surface: segment the welded mesh.
  const WeldedMesh welded = weld_duplicate_vertices(mesh);
  for (auto& s : seeds) s.vertex = welded.to_welded[static_cast<size_t>(s.vertex)];
  ToothSegmenter seg(welded.mesh, seeds.empty() ? options : with_centred_seeds(options));
  for (const auto& s : strokes) seg.paint(s);
  SegmentationRecord rec;
  Jaw jaw = jaw_flag;
  if (seeds.empty()) {
    AutomaticOptions ao;
    ao.jaw = jaw_flag;
    jaw = segment_automatically(seg, ao).jaw;
    rec.mode = "automatic";
  } else {
    seg.set_seeds(seeds);
    rec.mode = "seeded";
    bool all_numbered = true;
    for (const auto& s : seeds) all_numbered = all_numbered && s.fdi > 0;
    if (!all_numbered) {
      const ArchFrame frame = find_arch_frame(seg.mesh(), seg.topology(), seg.curvature());
      jaw = renumber_teeth(seg, frame, jaw_flag);
    } else if (jaw == Jaw::kUnknown) {
      jaw = jaw_of_seeds(seeds);
    }
  }
  if (tty) fmt::print(stderr, "\n");
  ToothLabels labels = seg.tooth_labels(jaw);
  // Each side of a seam takes the label of its own faces.
  const std::vector<int> by_faces = to_welded_by_faces(labels.labels, welded.to_welded, mesh);
  labels.labels = unweld(labels.labels, by_faces);
  labels.instances = unweld(labels.instances, by_faces);
  labels.id_patient = fs::path(a.scan).stem().string();
  rec.jaw = jaw;
  rec.seeds = seg.seeds();
  rec.strokes = seg.strokes();
  std::set<int> teeth;
  for (int l : labels.labels)
    if (l > 0) teeth.insert(l);
  rec.teeth.assign(teeth.begin(), teeth.end());
  if (!a.out.empty()) save_into_case(a, mesh, labels, rec, welded);
  if (!a.labels.empty()) write_labels(labels, a.labels);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.json) {
    nlohmann::json j = {{"scan", a.scan},     {"mode", rec.mode},          {"jaw", jaw_name(jaw)},
                        {"teeth", rec.teeth}, {"seeds", rec.seeds.size()}, {"strokes", rec.strokes.size()},
                        {"seconds", secs}};
    fmt::print("{}\n", j.dump());
  } else {
    std::string list;
    for (int t : rec.teeth) list += fmt::format("{} ", t);
    fmt::print("{}: {} mode, {} jaw, {} teeth: {}({:.2f} s)\n", a.scan, rec.mode, jaw_name(jaw),
               rec.teeth.size(), list, secs);
  }
}

}  // namespace

void add_segment_command(CLI::App& app) {
  auto a = std::make_shared<SegmentArgs>();
  auto* cmd = app.add_subcommand("segment", "Segment the crowns of a scanned arch and number them (FDI)");
  cmd->add_option("scan", a->scan, "scan mesh (STL, PLY, OBJ)")->required();
  cmd->add_option(
      "-o,--output", a->out,
      "case folder (docs/cases.md), created or updated: the scan and its labels become the case's "
      "upper or lower arch, the seeds and strokes its segmentation_<jaw> document");
  cmd->add_option("--seeds", a->seeds,
                  "seeds JSON {\"seeds\": [{\"vertex\"|\"point\", \"fdi\"}]} (seeded mode)");
  cmd->add_option(
      "--seeds-from-labels", a->seed_labels,
      "seeded mode with one seed per tooth of this label JSON, at the crown's most central vertex "
      "(evaluation: what a user would click)");
  cmd->add_option("--paint", a->paint,
                  "paint strokes JSON {\"strokes\": [{\"center\", \"radius\", \"mode\"}]}");
  cmd->add_option("--labels", a->labels, "also write per-vertex Teeth3DS label JSON (input vertex order)");
  cmd->add_option("--jaw", a->jaw, "upper, lower or auto (detected from the scan)")->capture_default_str();
  cmd->add_flag("--json", a->json, "print a JSON summary");
  cmd->callback([a] { run_segment(*a); });
}

}  // namespace orthoset::cli
