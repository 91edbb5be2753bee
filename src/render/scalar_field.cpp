#include "render/scalar_field.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

const std::vector<std::string> kBuiltins = {"curvature", "mean-curvature", "k-max",
                                            "k-min",     "gaussian",       "height"};

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open the scalar field file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<double> from_json(const std::filesystem::path& path, const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, std::string("malformed JSON (") + e.what() + ")");
  }
  const nlohmann::json* array = nullptr;
  if (j.is_array()) {
    array = &j;
  } else if (j.is_object()) {
    if (j.contains("values") && j["values"].is_array()) {
      array = &j["values"];
    } else {
      for (const auto& [key, value] : j.items()) {
        if (value.is_array()) {
          if (array) throw FormatError(path, "several arrays and no \"values\": which one is the field?");
          array = &value;
        }
      }
    }
  }
  if (!array) throw FormatError(path, "no array of numbers (expected [..] or {\"values\": [..]})");
  std::vector<double> out;
  out.reserve(array->size());
  for (const auto& v : *array) {
    if (v.is_number()) {
      out.push_back(v.get<double>());
    } else if (v.is_null()) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
    } else {
      throw FormatError(path, "entry " + std::to_string(out.size()) + " is not a number");
    }
  }
  return out;
}

std::vector<double> from_text(const std::filesystem::path& path, const std::string& text) {
  std::vector<double> out;
  size_t i = 0, line = 1;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (c == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',' || c == ';') {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) && text[j] != ',' &&
           text[j] != ';')
      ++j;
    const std::string token = text.substr(i, j - i);
    double v = 0.0;
    if (token == "nan" || token == "NaN") {
      v = std::numeric_limits<double>::quiet_NaN();
    } else {
      const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
      if (ec != std::errc() || ptr != token.data() + token.size()) {
        throw FormatError(path, "line " + std::to_string(line) + ": '" + token + "' is not a number");
      }
    }
    out.push_back(v);
    i = j;
  }
  return out;
}

struct PlyProperty {
  std::string name, type, list_count_type;  // list_count_type empty for scalars
};
struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

size_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

template <typename T>
T load(const char* p, bool swap) {
  char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

double ply_value(const char* p, const std::string& t, bool swap) {
  if (t == "char" || t == "int8") return load<std::int8_t>(p, swap);
  if (t == "uchar" || t == "uint8") return load<std::uint8_t>(p, swap);
  if (t == "short" || t == "int16") return load<std::int16_t>(p, swap);
  if (t == "ushort" || t == "uint16") return load<std::uint16_t>(p, swap);
  if (t == "int" || t == "int32") return load<std::int32_t>(p, swap);
  if (t == "uint" || t == "uint32") return load<std::uint32_t>(p, swap);
  if (t == "float" || t == "float32") return load<float>(p, swap);
  return load<double>(p, swap);
}

}  // namespace

std::vector<double> read_ply_vertex_property(const std::filesystem::path& path, const std::string& property) {
  const std::string data = read_text(path);
  if (data.compare(0, 3, "ply") != 0) throw FormatError(path, "not a PLY file");
  const size_t end = data.find("end_header");
  if (end == std::string::npos) throw FormatError(path, "PLY header without end_header");
  size_t body = data.find('\n', end);
  if (body == std::string::npos) throw FormatError(path, "PLY header without end of line");
  ++body;
  std::istringstream header(data.substr(0, end));
  std::string line, format;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      ls >> format;
    } else if (word == "element") {
      PlyElement e;
      ls >> e.name >> e.count;
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      PlyProperty p;
      ls >> p.type;
      if (p.type == "list") ls >> p.list_count_type >> p.type;
      ls >> p.name;
      elements.back().properties.push_back(p);
    }
  }
  const bool ascii = format == "ascii";
  const bool swap = format == "binary_big_endian";
  if (!ascii && format != "binary_little_endian" && !swap)
    throw FormatError(path, "unknown PLY format '" + format + "'");
  // Elements before "vertex" are skipped; with lists among them a binary file cannot be skipped cheaply.
  size_t offset = body;
  std::istringstream ascii_body(ascii ? data.substr(body) : std::string());
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    int column = -1;
    size_t record = 0, byte = 0;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (ply_type_size(p.type) == 0) throw FormatError(path, "unknown PLY type '" + p.type + "'");
      if (p.name == property && p.list_count_type.empty()) {
        column = static_cast<int>(k);
        byte = record;
      }
      if (!p.list_count_type.empty() && !ascii) {
        if (is_vertex) throw FormatError(path, "vertex lists are not supported");
        throw FormatError(path, "cannot skip element '" + e.name + "' (lists) before the vertices");
      }
      record += ply_type_size(p.type);
    }
    if (!is_vertex) {
      if (ascii) {
        for (size_t i = 0; i < e.count; ++i) std::getline(ascii_body, line);
      } else {
        offset += record * e.count;
      }
      continue;
    }
    if (column < 0) throw FormatError(path, "the vertices have no scalar property '" + property + "'");
    std::vector<double> out;
    if (e.count > data.size()) throw FormatError(path, "vertex count exceeds the file size");
    out.reserve(e.count);
    if (ascii) {
      for (size_t i = 0; i < e.count; ++i) {
        if (!std::getline(ascii_body, line))
          throw FormatError(path, "truncated: vertex " + std::to_string(i) + " missing");
        std::istringstream ls(line);
        double v = 0.0;
        for (int k = 0; k <= column; ++k) {
          if (!(ls >> v)) throw FormatError(path, "vertex " + std::to_string(i) + " has too few values");
        }
        out.push_back(v);
      }
    } else {
      if (offset + record * e.count > data.size()) throw FormatError(path, "truncated vertex data");
      const std::string& type = e.properties[static_cast<size_t>(column)].type;
      for (size_t i = 0; i < e.count; ++i)
        out.push_back(ply_value(data.data() + offset + i * record + byte, type, swap));
    }
    return out;
  }
  throw FormatError(path, "no vertex element");
}

bool is_builtin_scalar_field(const std::string& spec) {
  return std::find(kBuiltins.begin(), kBuiltins.end(), spec) != kBuiltins.end();
}

ScalarField load_scalar_field(const std::string& spec, const Mesh& mesh, const ScalarFieldOptions& options) {
  ScalarField field;
  if (is_builtin_scalar_field(spec)) {
    if (spec == "height") {
      double lo = std::numeric_limits<double>::infinity();
      for (const Vec3& p : mesh.positions) lo = std::min(lo, p.dot(options.height_axis));
      for (const Vec3& p : mesh.positions) field.values.push_back(p.dot(options.height_axis) - lo);
      field.title = "height (mm)";
      return field;
    }
    CurvatureOptions co;
    co.radius = options.curvature_radius;
    const Curvature k = principal_curvature(mesh, co);
    if (spec == "k-max") {
      field.values = k.k_max;
      field.title = "k max (1/mm)";
    } else if (spec == "k-min") {
      field.values = k.k_min;
      field.title = "k min (1/mm)";
    } else if (spec == "gaussian") {
      field.values = k.gaussian();
      field.title = "Gaussian curvature (1/mm^2)";
    } else {
      field.values = k.mean();
      field.title = "mean curvature (1/mm)";
    }
    return field;
  }
  if (spec.rfind("ply:", 0) == 0) {
    if (options.mesh_path.empty())
      throw InvalidInput("Scalar field '" + spec + "' needs the mesh's PLY file.");
    field.values = read_ply_vertex_property(options.mesh_path, spec.substr(4));
    if (field.values.size() != mesh.positions.size()) {
      throw InvalidInput(options.mesh_path.string() + ": property '" + spec.substr(4) + "' has " +
                         std::to_string(field.values.size()) + " values for " +
                         std::to_string(mesh.positions.size()) + " vertices.");
    }
    field.title = spec.substr(4);
    return field;
  }
  const std::filesystem::path path(spec);
  if (!std::filesystem::exists(path)) {
    throw InvalidInput("Scalar field '" + spec + "' is neither a file, ply:NAME nor a built-in field (" +
                       "curvature, mean-curvature, k-max, k-min, gaussian, height).");
  }
  const std::string text = read_text(path);
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  field.values = ext == ".json" ? from_json(path, text) : from_text(path, text);
  if (field.values.size() != mesh.positions.size()) {
    throw InvalidInput(path.string() + " has " + std::to_string(field.values.size()) +
                       " values but the mesh has " + std::to_string(mesh.positions.size()) + " vertices.");
  }
  field.title = path.stem().string();
  return field;
}

}  // namespace orthoset
