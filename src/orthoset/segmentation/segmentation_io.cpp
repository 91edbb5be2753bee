#include "orthoset/segmentation/segmentation_io.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "orthoset/io/json_integer.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json parse_json(const std::string& text, const std::filesystem::path& name) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(name, std::string("is not valid JSON (") + e.what() + ")");
  }
}

// An integer JSON value in [lo, hi], else FormatError naming `what`.
int int_in(const nlohmann::json& j, long long lo, long long hi, const std::filesystem::path& name,
           const std::string& what) {
  if (!j.is_number_integer()) throw FormatError(name, "\"" + what + "\" must be an integer");
  const long long v = json_integer(j).value_or(std::numeric_limits<long long>::max());
  if (v < lo || v > hi)
    throw FormatError(name, "\"" + what + "\" is " + j.dump() + ", outside [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return static_cast<int>(v);
}

int fdi_or_zero(const nlohmann::json& j, const std::filesystem::path& name) {
  const int fdi = int_in(j, 0, 99, name, "fdi");
  if (fdi != 0 && !is_valid_fdi(fdi))
    throw FormatError(name, "\"fdi\" must be 0 or a valid FDI tooth number");
  return fdi;
}

// An optional length in mm: absent -> `absent`; present -> a number >= 0 (> 0 when `positive`).
double length_mm(const nlohmann::json& s, const char* key, double absent, const std::filesystem::path& name) {
  if (!s.contains(key)) return absent;
  const auto& v = s[key];
  if (!v.is_number() || !(v.get<double>() >= 0) || !std::isfinite(v.get<double>()))
    throw FormatError(name, std::string("\"") + key + "\" must be a number >= 0 (mm)");
  return v.get<double>();
}

Vec3 vec3(const nlohmann::json& j, const std::filesystem::path& path, const char* what) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw FormatError(path, std::string("\"") + what + "\" must be [x, y, z] in mm");
  const Vec3 v{j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
  if (!v.allFinite()) throw FormatError(path, std::string("\"") + what + "\" must be finite");
  return v;
}

int nearest_vertex(const Mesh& mesh, const Vec3& p) {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double d = (mesh.positions[static_cast<size_t>(v)] - p).squaredNorm();
    if (d < bd) bd = d, best = v;
  }
  return best;
}

const char* jaw_name(Jaw j) {
  return j == Jaw::kUpper ? "upper" : (j == Jaw::kLower ? "lower" : "unknown");
}

PaintStroke stroke_from(const nlohmann::json& s, const std::filesystem::path& name) {
  if (!s.is_object() || !s.contains("center")) throw FormatError(name, "every stroke needs a \"center\"");
  PaintStroke p;
  p.center = vec3(s["center"], name, "center");
  if (s.contains("radius")) {
    if (!s["radius"].is_number() || !(s["radius"].get<double>() > 0) ||
        !std::isfinite(s["radius"].get<double>()))
      throw FormatError(name, "\"radius\" must be a positive number (mm)");
    p.radius = s["radius"].get<double>();
  }
  if (s.contains("mode")) {
    const auto& m = s["mode"];
    if (!m.is_string() || (m.get<std::string>() != "add" && m.get<std::string>() != "erase"))
      throw FormatError(name, "\"mode\" must be \"add\" or \"erase\"");
    p.mode = m.get<std::string>() == "add" ? PaintMode::kAdd : PaintMode::kErase;
  }
  return p;
}

}  // namespace

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError(tmp, "cannot create the file");
    out << text;
    out.flush();
    if (!out) throw IoError(tmp, "cannot write the file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IoError(path, "cannot rename the temporary file into place");
  }
}

std::vector<ToothSeed> parse_seeds(const std::string& text, const std::filesystem::path& name,
                                   const Mesh& mesh) {
  const auto j = parse_json(text, name);
  if (!j.is_object() || !j.contains("seeds") || !j["seeds"].is_array())
    throw FormatError(name, "expected {\"seeds\": [...]}");
  std::vector<ToothSeed> out;
  for (const auto& s : j["seeds"]) {
    if (!s.is_object()) throw FormatError(name, "every seed must be an object");
    ToothSeed t;
    if (s.contains("vertex")) {
      if (!s["vertex"].is_number_integer()) throw FormatError(name, "\"vertex\" must be an integer");
      t.vertex = int_in(s["vertex"], 0, mesh.num_vertices() - 1LL, name, "vertex");
    } else if (s.contains("point")) {
      if (mesh.num_vertices() == 0) throw FormatError(name, "a seed \"point\" needs a mesh with vertices");
      t.vertex = nearest_vertex(mesh, vec3(s["point"], name, "point"));
    } else {
      throw FormatError(name, "a seed needs \"vertex\" or \"point\"");
    }
    if (s.contains("fdi")) t.fdi = fdi_or_zero(s["fdi"], name);
    t.free_radius = length_mm(s, "free_radius", t.free_radius, name);
    t.free_cap = length_mm(s, "free_cap", t.free_cap, name);
    out.push_back(t);
  }
  return out;
}

std::vector<ToothSeed> read_seeds(const std::filesystem::path& path, const Mesh& mesh) {
  return parse_seeds(file_text(path), path, mesh);
}

std::vector<PaintStroke> parse_strokes(const std::string& text, const std::filesystem::path& name) {
  const auto j = parse_json(text, name);
  if (!j.is_object() || !j.contains("strokes") || !j["strokes"].is_array())
    throw FormatError(name, "expected {\"strokes\": [...]}");
  std::vector<PaintStroke> out;
  for (const auto& s : j["strokes"]) out.push_back(stroke_from(s, name));
  return out;
}

std::vector<PaintStroke> read_strokes(const std::filesystem::path& path) {
  return parse_strokes(file_text(path), path);
}

nlohmann::json segmentation_record_json(const SegmentationRecord& r, const Mesh& mesh) {
  nlohmann::json j;
  j["format"] = "orthoset-segmentation";
  j["version"] = 1;
  j["jaw"] = jaw_name(r.jaw);
  j["mode"] = r.mode;
  j["seeds"] = nlohmann::json::array();
  for (const auto& s : r.seeds) {
    const Vec3& p = mesh.positions[static_cast<size_t>(s.vertex)];
    j["seeds"].push_back({{"vertex", s.vertex}, {"point", {p.x(), p.y(), p.z()}}, {"fdi", s.fdi}});
    if (s.free_radius >= 0) j["seeds"].back()["free_radius"] = s.free_radius;
    if (s.free_cap >= 0) j["seeds"].back()["free_cap"] = s.free_cap;
  }
  j["strokes"] = nlohmann::json::array();
  for (const auto& s : r.strokes)
    j["strokes"].push_back({{"center", {s.center.x(), s.center.y(), s.center.z()}},
                            {"radius", s.radius},
                            {"mode", s.mode == PaintMode::kAdd ? "add" : "erase"}});
  j["teeth"] = r.teeth;
  return j;
}

void write_segmentation_record(const SegmentationRecord& r, const Mesh& mesh,
                               const std::filesystem::path& path) {
  write_text_atomically(path, segmentation_record_json(r, mesh).dump(1) + "\n");
}

SegmentationRecord segmentation_record_from_json(const nlohmann::json& j, const std::filesystem::path& path) {
  if (!j.is_object() || !j.contains("format") || j["format"] != "orthoset-segmentation")
    throw FormatError(path, "is not an Orthoset segmentation record");
  if (j.contains("version") && int_in(j["version"], 0, 1 << 30, path, "version") > 1)
    throw FormatError(path, "is of a newer segmentation record version");
  SegmentationRecord r;
  const auto list = [&](const char* key) {
    if (j.contains(key) && !j[key].is_array())
      throw FormatError(path, std::string("\"") + key + "\" must be a list");
    return j.contains(key) ? j[key] : nlohmann::json::array();
  };
  const auto text = [&](const char* key, const char* absent) {
    if (!j.contains(key)) return std::string(absent);
    if (!j[key].is_string()) throw FormatError(path, std::string("\"") + key + "\" must be a string");
    return j[key].get<std::string>();
  };
  const std::string jaw = text("jaw", "unknown");
  r.jaw = jaw == "upper" ? Jaw::kUpper : (jaw == "lower" ? Jaw::kLower : Jaw::kUnknown);
  r.mode = text("mode", "automatic");
  for (const auto& s : list("seeds")) {
    if (!s.is_object() || !s.contains("vertex")) throw FormatError(path, "every seed needs a \"vertex\"");
    ToothSeed t;
    t.vertex = int_in(s["vertex"], 0, std::numeric_limits<int>::max(), path, "vertex");
    if (s.contains("fdi")) t.fdi = fdi_or_zero(s["fdi"], path);
    t.free_radius = length_mm(s, "free_radius", -1.0, path);
    t.free_cap = length_mm(s, "free_cap", -1.0, path);
    r.seeds.push_back(t);
  }
  for (const auto& s : list("strokes")) r.strokes.push_back(stroke_from(s, path));
  for (const auto& f : list("teeth")) {
    const int fdi = int_in(f, 11, 85, path, "teeth");
    if (!is_valid_fdi(fdi))
      throw FormatError(path, "\"teeth\" holds " + std::to_string(fdi) + ", not an FDI number");
    r.teeth.push_back(fdi);
  }
  return r;
}

SegmentationRecord parse_segmentation_record(const std::string& text, const std::filesystem::path& name) {
  return segmentation_record_from_json(parse_json(text, name), name);
}

SegmentationRecord read_segmentation_record(const std::filesystem::path& path) {
  return parse_segmentation_record(file_text(path), path);
}

}  // namespace orthoset
