#include "orthoset/caseio/case.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdint>
#include <limits>
#include <set>

#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/json_integer.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/io/ply.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::uint64_t fnv1a64(std::string_view data) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char ch : data) {
    h ^= static_cast<unsigned char>(ch);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string hex16(std::uint64_t x) {
  return fmt::format("{:016x}", x);
}

bool valid_document_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char ch : name) {
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_')) return false;
  }
  return true;
}

// A file name the manifest may list: plain, inside the folder, no hidden or temporary names.
bool valid_file_name(const std::string& name) {
  if (name.empty() || name.size() > 200 || name[0] == '.') return false;
  return name.find('/') == std::string::npos && name.find('\\') == std::string::npos;
}

const char* jaw_key(bool upper) {
  return upper ? "upper" : "lower";
}

// Reads and checks the manifest's envelope (format, schema version); the rest is checked on use.
json read_manifest(const fs::path& folder) {
  const fs::path path = folder / kCaseManifestName;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw CaseError(folder,
                    fmt::format("not an Orthoset case: there is no {} in this folder", kCaseManifestName));
  }
  std::string text;
  try {
    text = read_file_bytes(path);
  } catch (const IoError& e) {
    throw CaseError(path, fmt::format("the manifest cannot be read ({})", e.what()));
  }
  json m;
  try {
    m = json::parse(text);
  } catch (const json::exception& e) {
    throw CaseError(path, fmt::format("the manifest is not valid JSON, it may be truncated ({})", e.what()));
  }
  if (!m.is_object() || !m.contains("format") || m["format"] != "orthoset-case") {
    throw CaseError(path,
                    "the manifest is not an Orthoset case manifest (\"format\" is not \"orthoset-case\")");
  }
  const auto version = m.find("schema_version");
  if (version == m.end() || !version->is_number_integer()) {
    throw CaseError(path, "the manifest has no integer \"schema_version\"");
  }
  // An integer beyond int's range reads as newer (or older), never wrapped into the readable range.
  const long long v = json_integer(*version).value_or(std::numeric_limits<long long>::max());
  if (v > kCaseSchemaVersion) {
    throw CaseError(path,
                    fmt::format("the case has schema version {}, written by a newer Orthoset ({}); this "
                                "build reads versions up to {}: update Orthoset to open it",
                                v,
                                m.contains("written_by") && m["written_by"].is_string()
                                    ? m["written_by"].get<std::string>()
                                    : "unknown",
                                kCaseSchemaVersion));
  }
  if (v < 1) throw CaseError(path, fmt::format("the manifest has an invalid schema_version {}", v));
  // Migrations of older schemas go here, one step per version (none yet: 1 is the first).
  return m;
}

// The names of every file a manifest lists.
std::set<std::string> listed_files(const json& m) {
  std::set<std::string> names;
  auto add = [&](const json& entry) {
    if (entry.is_object() && entry.contains("path") && entry["path"].is_string()) {
      names.insert(entry["path"].get<std::string>());
    }
  };
  if (m.contains("arches") && m["arches"].is_object()) {
    for (const auto& [jaw, arch] : m["arches"].items()) {
      if (!arch.is_object()) continue;
      for (const auto& [role, entry] : arch.items()) add(entry);
    }
  }
  if (m.contains("documents") && m["documents"].is_object()) {
    for (const auto& [name, entry] : m["documents"].items()) add(entry);
  }
  return names;
}

// Reads a file the manifest lists and checks its size and checksum.
std::string load_listed(const fs::path& folder, const json& entry, const std::string& role) {
  const fs::path manifest = folder / kCaseManifestName;
  if (!entry.is_object() || !entry.contains("path") || !entry["path"].is_string() ||
      !entry.contains("bytes") || !entry["bytes"].is_number_unsigned() || !entry.contains("fnv1a64") ||
      !entry["fnv1a64"].is_string()) {
    throw CaseError(manifest,
                    fmt::format("the entry for {} needs \"path\", \"bytes\" and \"fnv1a64\"", role));
  }
  const std::string name = entry["path"].get<std::string>();
  if (!valid_file_name(name)) {
    throw CaseError(manifest,
                    fmt::format("the {} file \"{}\" is not a plain file name inside the case", role, name));
  }
  const fs::path path = folder / name;
  std::string bytes;
  try {
    bytes = read_file_bytes(path);
  } catch (const IoError& e) {
    throw CaseError(path, fmt::format("the {} file listed in {} is missing or unreadable ({})", role,
                                      kCaseManifestName, e.what()));
  }
  const auto expected = entry["bytes"].get<std::uint64_t>();
  if (bytes.size() != expected) {
    throw CaseError(path,
                    fmt::format("the {} file has {} bytes but the manifest lists {}: it is truncated or was "
                                "changed outside Orthoset",
                                role, bytes.size(), expected));
  }
  if (hex16(fnv1a64(bytes)) != entry["fnv1a64"].get<std::string>()) {
    throw CaseError(path, fmt::format("the {} file's checksum does not match the manifest: it was changed or "
                                      "damaged outside Orthoset",
                                      role));
  }
  return bytes;
}

struct PendingFile {
  std::string role;  ///< e.g. "upper-scan", "document-settings"
  std::string extension;
  std::string bytes;
  json entry() const {
    const std::string hash = hex16(fnv1a64(bytes));
    return {
        {"path", fmt::format("{}.{}{}", role, hash, extension)}, {"bytes", bytes.size()}, {"fnv1a64", hash}};
  }
};

std::string labels_bytes(const ToothLabels& labels, const fs::path& folder) {
  // write_labels only writes files: use a hidden scratch file in the case folder.
  static int counter = 0;
  const fs::path scratch = folder / fmt::format(".labels-scratch-{}-{}.json", ::getpid(), counter++);
  write_labels(labels, scratch);
  std::string bytes = read_file_bytes(scratch);
  std::error_code ec;
  fs::remove(scratch, ec);
  return bytes;
}

}  // namespace

int case_schema_version(const fs::path& folder) {
  return read_manifest(folder)["schema_version"].get<int>();
}

void save_case(const Case& c, const fs::path& folder) {
  std::set<std::string> old_files;
  std::error_code ec;
  if (fs::exists(folder / kCaseManifestName, ec)) {
    try {
      old_files = listed_files(read_manifest(folder));
    } catch (const CaseError& e) {
      throw CaseError(folder, fmt::format("refusing to overwrite the case there: {}", e.what()));
    }
  }
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder)) throw IoError(folder, "cannot create the case folder");

  std::vector<PendingFile> files;
  json arches = json::object();
  for (const bool upper : {true, false}) {
    const auto& arch = upper ? c.upper : c.lower;
    if (!arch) continue;
    const std::string jaw = jaw_key(upper);
    validate(arch->scan, fmt::format("case {} scan", jaw));
    if (arch->scan.empty()) throw InvalidInput(fmt::format("case {} scan has no faces", jaw));
    files.push_back({jaw + "-scan", ".ply", write_ply_binary(arch->scan)});
    arches[jaw]["scan"] = files.back().entry();
    if (arch->labels) {
      check_labels_match(*arch->labels, arch->scan, jaw + " labels", jaw + " scan");
      files.push_back({jaw + "-labels", ".json", labels_bytes(*arch->labels, folder)});
      arches[jaw]["labels"] = files.back().entry();
    }
  }
  json documents = json::object();
  for (const auto& [name, doc] : c.documents) {
    if (!valid_document_name(name)) {
      throw InvalidInput(fmt::format("case document name \"{}\" must be 1-64 characters of [a-z0-9_]", name));
    }
    files.push_back({"document-" + name, ".json", doc.dump(2) + "\n"});
    documents[name] = files.back().entry();
  }

  // Data first, each atomically and under a content-derived name: the old manifest's files stay intact.
  std::set<std::string> new_files;
  for (const PendingFile& f : files) {
    const json entry = f.entry();
    const std::string name = entry["path"].get<std::string>();
    new_files.insert(name);
    const fs::path path = folder / name;
    if (fs::exists(path, ec) && fs::file_size(path, ec) == f.bytes.size() &&
        read_file_bytes(path) == f.bytes) {
      continue;  // unchanged since the last save
    }
    write_file_atomically(path, f.bytes);
  }
  json manifest = {{"format", "orthoset-case"},
                   {"schema_version", kCaseSchemaVersion},
                   {"written_by", std::string("orthoset ") + ORTHOSET_VERSION},
                   {"name", c.name},
                   {"patient_id", c.patient_id},
                   {"arches", arches},
                   {"documents", documents},
                   {"extra", c.extra.is_object() ? c.extra : json::object()}};
  write_file_atomically(folder / kCaseManifestName, manifest.dump(2) + "\n");  // the commit point
  for (const std::string& name : old_files) {
    if (!new_files.count(name) && valid_file_name(name)) fs::remove(folder / name, ec);
  }
}

Case load_case(const fs::path& folder) {
  const json m = read_manifest(folder);
  const fs::path manifest = folder / kCaseManifestName;
  Case c;
  try {
    c.name = m.value("name", std::string{});
    c.patient_id = m.value("patient_id", std::string{});
  } catch (const json::exception&) {
    throw CaseError(manifest, "\"name\" and \"patient_id\" must be strings");
  }
  if (m.contains("extra")) {
    if (!m["extra"].is_object()) throw CaseError(manifest, "\"extra\" must be an object");
    c.extra = m["extra"];
  }
  const json arches = m.value("arches", json::object());
  if (!arches.is_object()) throw CaseError(manifest, "\"arches\" must be an object");
  for (const auto& [jaw, arch] : arches.items()) {
    if (jaw != "upper" && jaw != "lower") {
      throw CaseError(manifest, fmt::format("unknown arch \"{}\" (expected \"upper\" or \"lower\")", jaw));
    }
    if (!arch.is_object() || !arch.contains("scan")) {
      throw CaseError(manifest, fmt::format("the {} arch has no \"scan\" entry", jaw));
    }
    ArchData data;
    const std::string scan_bytes = load_listed(folder, arch["scan"], jaw + " scan");
    const fs::path scan_path = folder / arch["scan"]["path"].get<std::string>();
    try {
      data.scan = read_mesh_from_memory(scan_bytes, scan_path.string());
    } catch (const Error& e) {
      throw CaseError(scan_path, fmt::format("the {} scan does not parse ({})", jaw, e.what()));
    }
    if (arch.contains("labels")) {
      const std::string label_bytes = load_listed(folder, arch["labels"], jaw + " labels");
      const fs::path label_path = folder / arch["labels"]["path"].get<std::string>();
      try {
        data.labels = read_labels_from_memory(label_bytes, label_path.string());
        check_labels_match(*data.labels, data.scan, label_path.string(), scan_path.string());
      } catch (const Error& e) {
        throw CaseError(label_path, fmt::format("the {} labels are invalid ({})", jaw, e.what()));
      }
    }
    (jaw == "upper" ? c.upper : c.lower) = std::move(data);
  }
  const json documents = m.value("documents", json::object());
  if (!documents.is_object()) throw CaseError(manifest, "\"documents\" must be an object");
  for (const auto& [name, entry] : documents.items()) {
    if (!valid_document_name(name))
      throw CaseError(manifest, fmt::format("invalid document name \"{}\"", name));
    const std::string bytes = load_listed(folder, entry, "document " + name);
    try {
      c.documents[name] = json::parse(bytes);
    } catch (const json::exception& e) {
      throw CaseError(folder / entry["path"].get<std::string>(),
                      fmt::format("the document {} is not valid JSON ({})", name, e.what()));
    }
  }
  return c;
}

}  // namespace orthoset
