// An Orthoset case on disk: a folder with a `case.json` manifest and the data files it lists.
//
//   case.json  {"format": "orthoset-case", "schema_version": 1, "written_by": "orthoset 0.1.0",
//               "name": "...", "patient_id": "...",
//               "arches": {"upper": {"scan": FILE, "labels": FILE}, "lower": {"scan": FILE}},
//               "documents": {"settings": FILE, "tooth_poses": FILE, ...},
//               "extra": {...}}
//   FILE       {"path": "upper-scan.<16 hex>.ply", "bytes": 123456, "fnv1a64": "<16 hex>"}
//
// Scans are binary PLY (lossless: double positions when float would round them), labels Teeth3DS JSON,
// documents JSON. Later issues add their data as documents (tooth poses, arch curve, stages, ...) or
// as new manifest sections with a schema_version bump; readers of an older schema are migrated on load.
//
// Saving is atomic as a whole: every data file is written under a content-derived name (temporary
// file + rename), the manifest is replaced last (temporary file + rename), and only then are the files
// the previous manifest listed and the new one does not removed. A crash at any point leaves either
// the old or the new case loadable. Files the manifest never listed are never touched.
//
// Loading validates everything: the manifest's JSON and fields, schema version, that each file is a
// plain name inside the folder, exists, has the listed size and checksum (so a truncated or edited
// file is caught), parses, and that labels match their scan. Any failure is a CaseError naming the
// case and the file. A broken or newer-schema case is never overwritten: save_case refuses it.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// The schema this build reads and writes.
inline constexpr int kCaseSchemaVersion = 1;
/// The manifest's file name inside a case folder.
inline constexpr const char* kCaseManifestName = "case.json";

/// One arch: its scan and, once segmented or imported, its per-vertex tooth labels.
struct ArchData {
  Mesh scan;                          ///< mm
  std::optional<ToothLabels> labels;  ///< one label per scan vertex when present
};

struct Case {
  std::string name;        ///< free text shown to the user
  std::string patient_id;  ///< free text; may be empty
  std::optional<ArchData> upper, lower;
  /// Named JSON documents of later stages, one file each. Names are [a-z0-9_]+; known names:
  /// "settings", "tooth_poses", "arch_curve", "stages".
  std::map<std::string, nlohmann::json> documents;
  /// Manifest keys of the "extra" object, kept unchanged through load and save.
  nlohmann::json extra = nlohmann::json::object();
};

/// Saves `c` into `folder` (created when missing). Throws CaseError when `folder` holds a case.json
/// that is broken or of a newer schema (it is left as it was), InvalidInput for a document name
/// outside [a-z0-9_]+ or labels that do not match their scan, IoError when a file cannot be written.
void save_case(const Case& c, const std::filesystem::path& folder);

/// Loads and validates the case in `folder`. Throws CaseError (naming the folder and the bad file).
Case load_case(const std::filesystem::path& folder);

/// The manifest's schema_version without loading the data; throws CaseError like load_case.
int case_schema_version(const std::filesystem::path& folder);

}  // namespace orthoset
