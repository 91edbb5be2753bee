#include "orthoset/segmentation/segmentation_io.hpp"

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

nlohmann::json parse_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, std::string("is not valid JSON (") + e.what() + ")");
  }
}

Vec3 vec3(const nlohmann::json& j, const std::filesystem::path& path, const char* what) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw FormatError(path, std::string("\"") + what + "\" must be [x, y, z] in mm");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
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

std::vector<ToothSeed> read_seeds(const std::filesystem::path& path, const Mesh& mesh) {
  const auto j = parse_file(path);
  if (!j.is_object() || !j.contains("seeds") || !j["seeds"].is_array())
    throw FormatError(path, "expected {\"seeds\": [...]}");
  std::vector<ToothSeed> out;
  for (const auto& s : j["seeds"]) {
    if (!s.is_object()) throw FormatError(path, "every seed must be an object");
    ToothSeed t;
    if (s.contains("vertex")) {
      if (!s["vertex"].is_number_integer()) throw FormatError(path, "\"vertex\" must be an integer");
      t.vertex = s["vertex"].get<int>();
      if (t.vertex < 0 || t.vertex >= mesh.num_vertices())
        throw FormatError(path, "seed vertex " + std::to_string(t.vertex) + " is not a vertex of the mesh");
    } else if (s.contains("point")) {
      t.vertex = nearest_vertex(mesh, vec3(s["point"], path, "point"));
    } else {
      throw FormatError(path, "a seed needs \"vertex\" or \"point\"");
    }
    if (s.contains("fdi")) {
      if (!s["fdi"].is_number_integer() || !is_valid_fdi(s["fdi"].get<int>()))
        throw FormatError(path, "\"fdi\" must be 0 or a valid FDI tooth number");
      t.fdi = s["fdi"].get<int>();
    }
    if (s.contains("free_radius")) {
      if (!s["free_radius"].is_number() || !(s["free_radius"].get<double>() >= 0))
        throw FormatError(path, "\"free_radius\" must be a number >= 0 (mm)");
      t.free_radius = s["free_radius"].get<double>();
    }
    if (s.contains("free_cap")) {
      if (!s["free_cap"].is_number() || !(s["free_cap"].get<double>() >= 0))
        throw FormatError(path, "\"free_cap\" must be a number >= 0 (mm)");
      t.free_cap = s["free_cap"].get<double>();
    }
    out.push_back(t);
  }
  return out;
}

std::vector<PaintStroke> read_strokes(const std::filesystem::path& path) {
  const auto j = parse_file(path);
  if (!j.is_object() || !j.contains("strokes") || !j["strokes"].is_array())
    throw FormatError(path, "expected {\"strokes\": [...]}");
  std::vector<PaintStroke> out;
  for (const auto& s : j["strokes"]) {
    if (!s.is_object() || !s.contains("center")) throw FormatError(path, "every stroke needs a \"center\"");
    PaintStroke p;
    p.center = vec3(s["center"], path, "center");
    if (s.contains("radius")) {
      if (!s["radius"].is_number() || !(s["radius"].get<double>() > 0))
        throw FormatError(path, "\"radius\" must be a positive number (mm)");
      p.radius = s["radius"].get<double>();
    }
    const std::string mode = s.value("mode", std::string("add"));
    if (mode != "add" && mode != "erase") throw FormatError(path, "\"mode\" must be \"add\" or \"erase\"");
    p.mode = mode == "add" ? PaintMode::kAdd : PaintMode::kErase;
    out.push_back(p);
  }
  return out;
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
  if (!j.is_object() || j.value("format", std::string()) != "orthoset-segmentation")
    throw FormatError(path, "is not an Orthoset segmentation record");
  if (j.value("version", 0) > 1) throw FormatError(path, "is of a newer segmentation record version");
  SegmentationRecord r;
  try {
    const std::string jaw = j.value("jaw", std::string("unknown"));
    r.jaw = jaw == "upper" ? Jaw::kUpper : (jaw == "lower" ? Jaw::kLower : Jaw::kUnknown);
    r.mode = j.value("mode", std::string("automatic"));
    for (const auto& s : j.value("seeds", nlohmann::json::array()))
      r.seeds.push_back({s.value("vertex", -1), s.value("fdi", 0), s.value("free_radius", -1.0),
                         s.value("free_cap", -1.0)});
    for (const auto& s : j.value("strokes", nlohmann::json::array())) {
      PaintStroke p;
      p.center = vec3(s.at("center"), path, "center");
      p.radius = s.value("radius", 1.0);
      p.mode = s.value("mode", std::string("add")) == "erase" ? PaintMode::kErase : PaintMode::kAdd;
      r.strokes.push_back(p);
    }
    r.teeth = j.value("teeth", std::vector<int>{});
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, std::string("malformed segmentation record: ") + e.what());
  }
  return r;
}

SegmentationRecord read_segmentation_record(const std::filesystem::path& path) {
  return segmentation_record_from_json(parse_file(path), path);
}

}  // namespace orthoset
