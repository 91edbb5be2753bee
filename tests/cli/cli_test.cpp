// The built `orthoset` program, run as a user would: exit codes, text and JSON output, files written.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/topology.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kOk = 0, kUsage = 2, kBadInput = 3, kCheckFailed = 5;

std::string cli() {
  return test::cli_path().string();
}
// Single-quoted for the shell (built with append: GCC 12 warns falsely on "'" + s + "'").
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s.append(p.string()).push_back('\'');
  return s;
}

int run(const std::string& args, std::string* out = nullptr) {
  return test::run_command(cli() + " " + args, out);
}

// Runs with --json and parses stdout (stderr goes to /dev/null so warnings cannot break the JSON).
json run_json(const std::string& args, int expected_rc = kOk) {
  std::string out;
  EXPECT_EQ(test::run_command(cli() + " " + args + " --json 2>/dev/null", &out), expected_rc) << args << "\n"
                                                                                              << out;
  try {
    return json::parse(out);
  } catch (const json::exception&) {
    ADD_FAILURE() << "not JSON: " << out;
    return {};
  }
}

// An STL-like soup of a sphere with a hole, a crumb of debris, a flipped face and a duplicate face.
Mesh damaged_scan() {
  Mesh m = test::icosphere(3, 20.0);
  std::erase_if(m.faces, [](const Face& f) { return std::find(f.begin(), f.end(), 0) != f.end(); });  // hole
  std::swap(m.faces[10][1], m.faces[10][2]);
  m.faces.push_back(m.faces[20]);
  const Mesh crumb = test::icosphere(1, 0.3, Vec3(50, 0, 0));
  const int base = m.num_vertices();
  m.positions.insert(m.positions.end(), crumb.positions.begin(), crumb.positions.end());
  for (Face f : crumb.faces) m.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  return m;
}

TEST(Cli, HelpOnEverySubcommandAndVersion) {
  for (const char* sub : {"info", "convert", "repair", "curvature", "version"}) {
    std::string out;
    EXPECT_EQ(run(std::string(sub) + " --help", &out), kOk) << sub;
    EXPECT_NE(out.find("Usage"), std::string::npos) << out;
  }
  std::string out;
  EXPECT_EQ(run("--version", &out), kOk);
  EXPECT_NE(out.find("orthoset "), std::string::npos);
  EXPECT_EQ(run("", &out), kUsage);
  EXPECT_EQ(run("info", &out), kUsage);  // FILE is required
  EXPECT_EQ(run("curvature a.ply b.ply --quantity nonsense", &out), kUsage);
}

TEST(Cli, InfoReportsCountsTopologyAndUnits) {
  const auto dir = test::temp_dir("cli_info");
  const Mesh m = test::icosphere(3, 20.0);
  write_mesh(m, dir / "sphere.ply");
  json j = run_json("info " + q(dir / "sphere.ply"));
  EXPECT_EQ(j["vertices"], m.num_vertices());
  EXPECT_EQ(j["faces"], m.num_faces());
  EXPECT_EQ(j["format"], "PLY");
  EXPECT_EQ(j["units"]["unit"], "mm");
  EXPECT_EQ(j["topology"]["components"], 1);
  EXPECT_EQ(j["holes"], 0);
  EXPECT_TRUE(j["topology"]["watertight"].get<bool>());
  EXPECT_NEAR(j["bounding_box_mm"]["extent"][0].get<double>(), 40.0, 1e-4);
  EXPECT_GT(j["enclosed_volume_mm3"].get<double>(), 30000.0);

  write_mesh(damaged_scan(), dir / "damaged.stl");
  j = run_json("info " + q(dir / "damaged.stl"));
  EXPECT_EQ(j["format"], "STL (binary)");
  EXPECT_EQ(j["topology"]["components"], 2);
  EXPECT_EQ(j["holes"], 1);
  EXPECT_FALSE(j["topology"]["manifold"].get<bool>());  // the duplicate face makes 3-face edges
  EXPECT_FALSE(j["topology"]["oriented"].get<bool>());

  write_mesh(test::icosphere(2, 0.035), dir / "metres.stl");
  j = run_json("info " + q(dir / "metres.stl"));
  EXPECT_EQ(j["units"]["unit"], "m");
  EXPECT_DOUBLE_EQ(j["units"]["scale_to_mm"].get<double>(), 1000.0);

  std::string out;
  EXPECT_EQ(run("info " + q(dir / "sphere.ply"), &out), kOk);
  for (const char* key : {"vertices", "faces", "bounding box", "units", "components", "holes", "manifold"}) {
    EXPECT_NE(out.find(key), std::string::npos) << key << "\n" << out;
  }
}

TEST(Cli, InfoErrorsHaveExitCodesAndMessages) {
  const auto dir = test::temp_dir("cli_info_errors");
  std::string out;
  EXPECT_EQ(run("info " + q(dir / "missing.ply"), &out), kBadInput);
  EXPECT_NE(out.find("missing.ply"), std::string::npos) << out;
  write_file_atomically(dir / "broken.ply",
                        "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n");
  EXPECT_EQ(run("info " + q(dir / "broken.ply"), &out), kBadInput);
  EXPECT_NE(out.find("broken.ply"), std::string::npos) << out;
}

TEST(Cli, InfoChecksLabelsAgainstTheirMesh) {
  const auto dir = test::temp_dir("cli_labels");
  const Mesh m = test::icosphere(2, 20.0);
  write_mesh(m, dir / "arch.ply");
  ToothLabels good;
  good.jaw = Jaw::kUpper;
  good.labels.assign(m.positions.size(), 0);
  for (size_t i = 0; i < 40; ++i) good.labels[i] = 11;
  for (size_t i = 40; i < 70; ++i) good.labels[i] = 21;
  write_labels(good, dir / "arch.json");
  json j = run_json("info " + q(dir / "arch.ply") + " --labels " + q(dir / "arch.json"));
  EXPECT_EQ(j["labels"]["tooth_count"], 2);
  EXPECT_EQ(j["labels"]["gingiva_vertices"], m.num_vertices() - 70);
  EXPECT_EQ(j["labels"]["jaw"], "upper");

  ToothLabels other = good;
  other.labels.resize(100);
  write_labels(other, dir / "other.json");
  std::string out;
  EXPECT_EQ(run("info " + q(dir / "arch.ply") + " --labels " + q(dir / "other.json"), &out), kCheckFailed);
  EXPECT_NE(out.find("other.json"), std::string::npos) << out;
  EXPECT_NE(out.find("another mesh"), std::string::npos) << out;
}

TEST(Cli, InfoReadsEveryScanAndLabelFileOfTheSharedData) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  int scans = 0;
  std::vector<fs::path> meshes;
  for (const auto& e : fs::directory_iterator(test::scans_dir())) {
    if (e.path().extension() == ".ply") meshes.push_back(e.path());
  }
  const fs::path unlabeled = test::shared_dir() / "data" / "unlabeled";
  if (fs::is_directory(unlabeled)) {
    for (const auto& e : fs::directory_iterator(unlabeled)) {
      if (e.path().extension() == ".ply") meshes.push_back(e.path());
    }
  }
  std::sort(meshes.begin(), meshes.end());
  for (const fs::path& mesh : meshes) {
    fs::path labels = mesh;
    labels.replace_extension(".json");
    std::string args = "info " + q(mesh);
    if (fs::exists(labels)) args += " --labels " + q(labels);
    std::string out;
    EXPECT_EQ(run(args + " >/dev/null", &out), kOk) << mesh << "\n" << out;
    ++scans;
  }
  EXPECT_GE(scans, 157);
  // A label file of another scan (different vertex count) is caught.
  const fs::path a = test::scans_dir() / "alsh-001C-upper.ply",
                 b = test::scans_dir() / "alsh-004C-upper.json";
  if (fs::exists(a) && fs::exists(b)) {
    std::string out;
    EXPECT_EQ(run("info " + q(a) + " --labels " + q(b), &out), kCheckFailed) << out;
    EXPECT_NE(out.find("alsh-004C-upper.json"), std::string::npos) << out;
  }
}

TEST(Cli, ConvertRoundTripsBetweenFormats) {
  const auto dir = test::temp_dir("cli_convert");
  const Mesh m = test::icosphere(2, 20.0);
  write_mesh(m, dir / "a.ply");
  EXPECT_EQ(run("convert " + q(dir / "a.ply") + " " + q(dir / "b.stl")), kOk);
  EXPECT_EQ(detect_format(dir / "b.stl"), MeshFormat::kStlBinary);
  EXPECT_EQ(run("convert " + q(dir / "b.stl") + " " + q(dir / "c.obj")), kOk);
  EXPECT_EQ(run("convert " + q(dir / "c.obj") + " " + q(dir / "d.ply")), kOk);
  const Mesh back = read_mesh(dir / "d.ply");
  EXPECT_EQ(back.num_vertices(), m.num_vertices());  // STL corners welded on read
  EXPECT_EQ(back.num_faces(), m.num_faces());
  EXPECT_TRUE(manifold_report(back).is_watertight());
  const json j = run_json("convert " + q(dir / "a.ply") + " " + q(dir / "e.mesh") + " --format obj");
  EXPECT_EQ(j["faces"], m.num_faces());
  EXPECT_EQ(detect_format(dir / "e.mesh"), MeshFormat::kObj);
  EXPECT_EQ(run("convert " + q(dir / "nothing.ply") + " " + q(dir / "f.ply")), kBadInput);
  EXPECT_FALSE(fs::exists(dir / "f.ply"));
}

TEST(Cli, RepairFixesADamagedScan) {
  const auto dir = test::temp_dir("cli_repair");
  write_mesh(damaged_scan(), dir / "in.stl");
  const json r =
      run_json("repair " + q(dir / "in.stl") + " " + q(dir / "out.ply") + " --min-area 5 --fill-holes 25");
  EXPECT_EQ(r["duplicate_faces_removed"], 1);
  EXPECT_EQ(r["debris_components_removed"], 1);
  EXPECT_EQ(r["holes_filled"], 1);
  EXPECT_EQ(r["faces_flipped"], 1);
  EXPECT_TRUE(r["after"]["watertight"].get<bool>());
  const Mesh out = read_mesh(dir / "out.ply");
  EXPECT_TRUE(manifold_report(out).is_watertight());
  EXPECT_EQ(manifold_report(out).components, 1);

  // Report only: orientation and non-manifold edges stay, and the report says so.
  const json keep =
      run_json("repair " + q(dir / "in.stl") + " " + q(dir / "kept.ply") + " --report-only-topology");
  EXPECT_GT(keep["after"]["inconsistent_edges"].get<int>(), 0);
  EXPECT_FALSE(keep["warnings"].empty());

  std::string text;
  EXPECT_EQ(run("repair " + q(dir / "in.stl") + " " + q(dir / "t.ply") + " --fill-holes 25", &text), kOk);
  EXPECT_NE(text.find("holes  1 filled"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << "no progress bar when stderr is not a terminal";
  EXPECT_EQ(run("repair " + q(dir / "in.stl") + " " + q(dir / "t.ply") + " --fill-holes -1"), kUsage);
}

TEST(Cli, RepairWarnsAboutUnits) {
  const auto dir = test::temp_dir("cli_repair_units");
  write_mesh(test::icosphere(2, 0.035), dir / "m.stl");
  std::string out;
  EXPECT_EQ(run("repair " + q(dir / "m.stl") + " " + q(dir / "mm.stl"), &out), kOk);
  EXPECT_NE(out.find("metres"), std::string::npos) << out;
  const json j = run_json("repair " + q(dir / "m.stl") + " " + q(dir / "mm.stl") + " --rescale");
  EXPECT_TRUE(j["rescaled"].get<bool>());
  const json info = run_json("info " + q(dir / "mm.stl"));
  EXPECT_EQ(info["units"]["unit"], "mm");
}

TEST(Cli, CurvatureWritesAColourMappedPly) {
  const auto dir = test::temp_dir("cli_curvature");
  write_mesh(test::icosphere(4, 10.0), dir / "sphere.stl");
  const json j = run_json("curvature " + q(dir / "sphere.stl") + " " + q(dir / "k.ply") + " --quantity mean");
  EXPECT_NEAR(j["median"].get<double>(), 0.1, 0.003);
  EXPECT_EQ(j["unit"], "1/mm");
  const Mesh k = read_mesh(dir / "k.ply");
  ASSERT_TRUE(k.has_colors());
  // Uniformly convex: every vertex is on the red side of the map (red channel >= blue).
  for (const Color& c : k.colors) EXPECT_GE(c.r, c.b);
  std::string out;
  EXPECT_EQ(run("curvature " + q(dir / "sphere.stl") + " " + q(dir / "k2.ply") + " -r 2", &out), kOk);
  EXPECT_NE(out.find("wrote"), std::string::npos);
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

TEST(Cli, ProgressBarOnATerminalOnly) {
  if (test::run_command("command -v script >/dev/null") != 0) GTEST_SKIP() << "script(1) absent";
  const auto dir = test::temp_dir("cli_progress");
  write_mesh(test::icosphere(6, 10.0), dir / "big.ply");  // 40962 vertices: progress in 20 chunks
  const std::string cmd = cli() + " curvature " + q(dir / "big.ply") + " " + q(dir / "k.ply");
  std::string piped, tty;
  ASSERT_EQ(test::run_command("ORTHOSET_PROGRESS_DELAY_S=0 " + cmd, &piped), kOk);
  EXPECT_EQ(piped.find("] 100%"), std::string::npos) << piped;  // not a terminal: no bar
  // script(1) gives the command a pseudo-terminal.
  ASSERT_EQ(test::run_command("ORTHOSET_PROGRESS_DELAY_S=0 script -qec \"" + cmd + "\" /dev/null", &tty),
            kOk);
  EXPECT_NE(tty.find("100% curvature"), std::string::npos) << tty;
  EXPECT_NE(tty.find('\r'), std::string::npos);
}

}  // namespace
}  // namespace orthoset
