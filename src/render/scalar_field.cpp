#include "render/scalar_field.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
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

}  // namespace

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
  const std::filesystem::path path(spec);
  if (!std::filesystem::exists(path)) {
    throw InvalidInput("Scalar field '" + spec + "' is neither a file nor a built-in field (" +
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
