// Cases on disk: round trip, atomic replacement, and every kind of damage giving a clear CaseError
// without the damaged case being overwritten.
#include "orthoset/caseio/case.hpp"

#include <fstream>

#include "orthoset/io/file_bytes.hpp"
#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Case sample_case() {
  Case c;
  c.name = "demo patient";
  c.patient_id = "P-001";
  ArchData upper;
  upper.scan = test::icosphere(2, 20.0);
  upper.scan.colors.assign(upper.scan.positions.size(), Color{200, 180, 170, 255});
  ToothLabels labels;
  labels.id_patient = "P-001";
  labels.jaw = Jaw::kUpper;
  labels.labels.assign(upper.scan.positions.size(), 0);
  for (size_t i = 0; i < labels.labels.size(); i += 3) labels.labels[i] = 11;
  upper.labels = labels;
  c.upper = upper;
  ArchData lower;
  lower.scan = test::box(Vec3(0.1, 0.2, 0.3), Vec3(60.5, 40.25, 10.125));
  c.lower = lower;
  c.documents["settings"] = {{"step_limit_mm", 0.2}, {"rotation_limit_deg", 2.0}};
  c.documents["tooth_poses"] = json::array({{{"fdi", 11}, {"t", {0.0, 1.0, 2.0}}}});
  c.extra = {{"future_key", "kept"}};
  return c;
}

fs::path manifest_of(const fs::path& dir) {
  return dir / kCaseManifestName;
}

json read_json(const fs::path& p) {
  return json::parse(read_file_bytes(p));
}

std::string file_of(const fs::path& dir, const char* jaw, const char* role) {
  return read_json(manifest_of(dir))["arches"][jaw][role]["path"].get<std::string>();
}

template <class F>
std::string case_error_message(F&& f) {
  try {
    f();
  } catch (const CaseError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no CaseError";
  return {};
}

TEST(Case, RoundTripKeepsEverything) {
  const auto dir = test::temp_dir("case_round_trip") / "case";
  const Case c = sample_case();
  save_case(c, dir);
  const Case back = load_case(dir);
  EXPECT_EQ(back.name, c.name);
  EXPECT_EQ(back.patient_id, c.patient_id);
  ASSERT_TRUE(back.upper && back.lower);
  EXPECT_EQ(back.upper->scan.positions, c.upper->scan.positions);  // lossless (double where needed)
  EXPECT_EQ(back.upper->scan.faces, c.upper->scan.faces);
  EXPECT_EQ(back.upper->scan.colors, c.upper->scan.colors);
  ASSERT_TRUE(back.upper->labels);
  EXPECT_EQ(back.upper->labels->labels, c.upper->labels->labels);
  EXPECT_EQ(back.upper->labels->jaw, Jaw::kUpper);
  EXPECT_FALSE(back.lower->labels);
  EXPECT_EQ(back.lower->scan.positions, c.lower->scan.positions);
  EXPECT_EQ(back.documents, c.documents);
  EXPECT_EQ(back.extra, c.extra);
  EXPECT_EQ(case_schema_version(dir), kCaseSchemaVersion);
  const json m = read_json(manifest_of(dir));
  EXPECT_EQ(m["format"], "orthoset-case");
  EXPECT_EQ(m["schema_version"], kCaseSchemaVersion);
}

TEST(Case, OneArchOnlyAndNoDocuments) {
  const auto dir = test::temp_dir("case_one_arch");
  Case c;
  c.lower = ArchData{test::box(Vec3::Zero(), Vec3(50, 40, 10)), std::nullopt};
  save_case(c, dir);
  const Case back = load_case(dir);
  EXPECT_FALSE(back.upper);
  ASSERT_TRUE(back.lower);
  EXPECT_TRUE(back.documents.empty());
}

TEST(Case, ResaveReplacesFilesAndLeavesForeignOnesAlone) {
  const auto dir = test::temp_dir("case_resave");
  Case c = sample_case();
  save_case(c, dir);
  const std::string old_scan = file_of(dir, "upper", "scan");
  std::ofstream(dir / "notes.txt") << "mine";
  c.upper->scan.positions[0].x() += 0.5;
  c.documents.erase("tooth_poses");
  save_case(c, dir);
  const std::string new_scan = file_of(dir, "upper", "scan");
  EXPECT_NE(old_scan, new_scan);
  EXPECT_FALSE(fs::exists(dir / old_scan));  // no longer listed: removed after the manifest switched
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  const Case back = load_case(dir);
  EXPECT_EQ(back.upper->scan.positions[0], c.upper->scan.positions[0]);
  EXPECT_EQ(back.documents.count("tooth_poses"), 0u);
  // Nothing but the listed files, the manifest and the foreign file is left (no temporaries).
  int count = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++count;
  }
  EXPECT_EQ(count, 1 + 3 + 1 + 1);  // manifest + upper scan/labels + lower scan + settings + notes.txt
}

TEST(Case, AnInterruptedSaveLeavesTheOldCaseLoadable) {
  const auto dir = test::temp_dir("case_interrupted");
  Case c = sample_case();
  save_case(c, dir);
  const std::string manifest_before = read_file_bytes(manifest_of(dir));
  // A save that wrote new data files but died before the manifest: simulate by writing a stray file
  // of the new content name and leaving the manifest as it was.
  std::ofstream(dir / "upper-scan.ffffffffffffffff.ply") << "partial";
  std::ofstream(dir / ".case.json.tmp-1-0") << "{\"format\": \"orth";
  const Case back = load_case(dir);
  EXPECT_EQ(back.upper->scan.positions, c.upper->scan.positions);
  EXPECT_EQ(read_file_bytes(manifest_of(dir)), manifest_before);
}

TEST(Case, TruncatedDataFileIsACaseError) {
  const auto dir = test::temp_dir("case_truncated");
  save_case(sample_case(), dir);
  const fs::path scan = dir / file_of(dir, "upper", "scan");
  fs::resize_file(scan, fs::file_size(scan) / 2);
  const std::string msg = case_error_message([&] { load_case(dir); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  EXPECT_NE(msg.find(scan.filename().string()), std::string::npos) << msg;
}

TEST(Case, EditedDataFileFailsTheChecksum) {
  const auto dir = test::temp_dir("case_edited");
  save_case(sample_case(), dir);
  const fs::path labels = dir / file_of(dir, "upper", "labels");
  std::string bytes = read_file_bytes(labels);
  bytes[bytes.size() / 2] = bytes[bytes.size() / 2] == '1' ? '2' : '1';
  write_file_atomically(labels, bytes);
  const std::string msg = case_error_message([&] { load_case(dir); });
  EXPECT_NE(msg.find("checksum"), std::string::npos) << msg;
}

TEST(Case, MissingDataFileIsACaseError) {
  const auto dir = test::temp_dir("case_missing");
  save_case(sample_case(), dir);
  fs::remove(dir / file_of(dir, "lower", "scan"));
  const std::string msg = case_error_message([&] { load_case(dir); });
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
}

TEST(Case, BrokenManifestIsACaseErrorAndIsNeverOverwritten) {
  const auto dir = test::temp_dir("case_broken");
  save_case(sample_case(), dir);
  std::string text = read_file_bytes(manifest_of(dir));
  text.resize(text.size() / 2);  // truncated manifest
  write_file_atomically(manifest_of(dir), text);
  std::string msg = case_error_message([&] { load_case(dir); });
  EXPECT_NE(msg.find("not valid JSON"), std::string::npos) << msg;
  msg = case_error_message([&] { save_case(sample_case(), dir); });
  EXPECT_NE(msg.find("refusing to overwrite"), std::string::npos) << msg;
  EXPECT_EQ(read_file_bytes(manifest_of(dir)), text);
}

TEST(Case, NewerSchemaIsRefusedAndKept) {
  const auto dir = test::temp_dir("case_newer");
  save_case(sample_case(), dir);
  json m = read_json(manifest_of(dir));
  m["schema_version"] = kCaseSchemaVersion + 1;
  m["written_by"] = "orthoset 9.0.0";
  const std::string text = m.dump(2);
  write_file_atomically(manifest_of(dir), text);
  std::string msg = case_error_message([&] { load_case(dir); });
  EXPECT_NE(msg.find("newer Orthoset"), std::string::npos) << msg;
  EXPECT_NE(msg.find("orthoset 9.0.0"), std::string::npos) << msg;
  EXPECT_THROW(save_case(sample_case(), dir), CaseError);
  EXPECT_EQ(read_file_bytes(manifest_of(dir)), text);
}

TEST(Case, ManifestFieldErrors) {
  const auto dir = test::temp_dir("case_fields");
  save_case(sample_case(), dir);
  const json good = read_json(manifest_of(dir));
  auto with = [&](const std::function<void(json&)>& edit) {
    json m = good;
    edit(m);
    write_file_atomically(manifest_of(dir), m.dump());
    return case_error_message([&] { load_case(dir); });
  };
  EXPECT_NE(with([](json& m) { m["format"] = "something-else"; }).find("not an Orthoset case"),
            std::string::npos);
  EXPECT_NE(with([](json& m) { m.erase("schema_version"); }).find("schema_version"), std::string::npos);
  EXPECT_NE(with([](json& m) {
              m["arches"]["upper"]["scan"]["path"] = "../../etc/passwd";
            }).find("plain file name"),
            std::string::npos);
  EXPECT_NE(with([](json& m) { m["arches"]["middle"] = m["arches"]["upper"]; }).find("unknown arch"),
            std::string::npos);
  EXPECT_NE(with([](json& m) { m["arches"]["upper"]["scan"].erase("bytes"); }).find("\"bytes\""),
            std::string::npos);
  // Labels listed for the other arch's scan: lengths differ.
  EXPECT_NE(
      with([](json& m) { m["arches"]["lower"]["labels"] = m["arches"]["upper"]["labels"]; }).find("labels"),
      std::string::npos);
  // Found by fuzz/case_fuzz.cpp: a "format" that is not a string escaped as a JSON library exception,
  // and a schema version beyond int's range wrapped into the readable range.
  EXPECT_NE(with([](json& m) { m["format"] = 7; }).find("not an Orthoset case"), std::string::npos);
  EXPECT_NE(with([](json& m) {
              m["schema_version"] = 4294967297ull;
              m["written_by"] = 3;
            }).find("newer Orthoset (unknown)"),
            std::string::npos);
  fs::remove(manifest_of(dir));
  EXPECT_NE(case_error_message([&] { load_case(dir); }).find("not an Orthoset case"), std::string::npos);
}

TEST(Case, SaveRejectsBadInputBeforeWritingAnything) {
  const auto dir = test::temp_dir("case_bad_input") / "c";
  Case c = sample_case();
  c.documents["Bad Name"] = json::object();
  EXPECT_THROW(save_case(c, dir), InvalidInput);
  c = sample_case();
  c.upper->labels->labels.pop_back();
  EXPECT_THROW(save_case(c, dir), InvalidInput);
  EXPECT_FALSE(fs::exists(manifest_of(dir)));
}

}  // namespace
}  // namespace orthoset
