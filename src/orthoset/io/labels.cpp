#include "orthoset/io/labels.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/json_integer.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

using nlohmann::json;

std::vector<int> int_array(const json& doc, const char* key, const std::string& name) {
  const auto& a = doc.at(key);
  if (!a.is_array()) throw FormatError(name, fmt::format("\"{}\" is not an array", key));
  std::vector<int> out;
  out.reserve(a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const auto& v = a[i];
    if (!v.is_number_integer()) {
      throw FormatError(name,
                        fmt::format("\"{}\"[{}] is not an integer ({})", key, i, v.dump().substr(0, 40)));
    }
    const long long x = json_integer(v).value_or(std::numeric_limits<long long>::max());
    if (x < -1000000 || x > 1000000) {
      throw FormatError(name, fmt::format("\"{}\"[{}] = {} is out of range", key, i, v.dump()));
    }
    out.push_back(static_cast<int>(x));
  }
  return out;
}

/// Quadrants (first FDI digit) that belong to a jaw: permanent and primary teeth.
bool quadrant_fits(int label, Jaw jaw) {
  if (label == 0) return true;
  const int q = label / 10;
  if (jaw == Jaw::kUpper) return q == 1 || q == 2 || q == 5 || q == 6;
  if (jaw == Jaw::kLower) return q == 3 || q == 4 || q == 7 || q == 8;
  return true;
}

}  // namespace

bool is_valid_fdi(int label) {
  if (label == 0) return true;
  const int q = label / 10, t = label % 10;
  if (q >= 1 && q <= 4) return t >= 1 && t <= 8;
  if (q >= 5 && q <= 8) return t >= 1 && t <= 5;
  return false;
}

ToothLabels read_labels_from_memory(const std::string& data, const std::string& name) {
  json doc;
  try {
    doc = json::parse(data);
  } catch (const json::parse_error& e) {
    throw FormatError(name, fmt::format("malformed JSON (byte {}): {}", e.byte, e.what()));
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    throw FormatError(name, fmt::format("malformed JSON: {}", e.what()));
  }
  if (!doc.is_object()) throw FormatError(name, "expected a JSON object with \"labels\"");
  if (!doc.contains("labels")) throw FormatError(name, "no \"labels\" array");
  ToothLabels out;
  out.labels = int_array(doc, "labels", name);
  if (out.labels.empty()) throw FormatError(name, "\"labels\" is empty");
  if (doc.contains("instances") && !doc["instances"].is_null())
    out.instances = int_array(doc, "instances", name);
  if (doc.contains("id_patient")) {
    const auto& id = doc["id_patient"];
    if (id.is_string()) {
      out.id_patient = id.get<std::string>();
    } else if (id.is_number_integer()) {
      out.id_patient = id.dump();
    } else if (!id.is_null()) {
      throw FormatError(name, "\"id_patient\" is neither a string nor an integer");
    }
  }
  if (doc.contains("jaw")) {
    const auto& jaw = doc["jaw"];
    const std::string j = jaw.is_string() ? jaw.get<std::string>() : std::string("?");
    if (j == "upper") {
      out.jaw = Jaw::kUpper;
    } else if (j == "lower") {
      out.jaw = Jaw::kLower;
    } else if (!jaw.is_null()) {
      throw FormatError(
          name, fmt::format("\"jaw\" is {}, expected \"upper\" or \"lower\"", jaw.dump().substr(0, 40)));
    }
  }
  for (size_t i = 0; i < out.labels.size(); ++i) {
    const int l = out.labels[i];
    if (!is_valid_fdi(l)) {
      throw FormatError(
          name,
          fmt::format("vertex {} has label {}, which is not an FDI tooth number (or 0 for gingiva)", i, l));
    }
    if (!quadrant_fits(l, out.jaw)) {
      throw FormatError(
          name, fmt::format("vertex {} has label {}, a tooth of the other jaw (the file says \"{}\")", i, l,
                            out.jaw == Jaw::kUpper ? "upper" : "lower"));
    }
  }
  if (!out.instances.empty()) {
    if (out.instances.size() != out.labels.size()) {
      throw FormatError(name,
                        fmt::format("{} instances for {} labels", out.instances.size(), out.labels.size()));
    }
    for (size_t i = 0; i < out.labels.size(); ++i) {
      if (out.instances[i] < 0 || (out.instances[i] == 0) != (out.labels[i] == 0)) {
        throw FormatError(
            name, fmt::format("vertex {}: instance {} does not fit label {} (0 must mean gingiva in both)", i,
                              out.instances[i], out.labels[i]));
      }
    }
  }
  return out;
}

ToothLabels read_labels(const std::filesystem::path& path) {
  return read_labels_from_memory(read_file_bytes(path), path.string());
}

void write_labels(const ToothLabels& labels, const std::filesystem::path& path) {
  for (size_t i = 0; i < labels.labels.size(); ++i) {
    if (!is_valid_fdi(labels.labels[i])) {
      throw InvalidInput(
          fmt::format("{}: vertex {} has label {}, not an FDI number", path.string(), i, labels.labels[i]));
    }
  }
  if (!labels.instances.empty() && labels.instances.size() != labels.labels.size()) {
    throw InvalidInput(fmt::format("{}: {} instances for {} labels", path.string(), labels.instances.size(),
                                   labels.labels.size()));
  }
  std::vector<int> instances = labels.instances;
  if (instances.empty()) {
    const std::set<int> teeth(labels.labels.begin(), labels.labels.end());
    std::map<int, int> number;
    int next = 1;
    for (int t : teeth) {
      if (t != 0) number[t] = next++;
    }
    instances.reserve(labels.labels.size());
    for (int l : labels.labels) instances.push_back(l == 0 ? 0 : number[l]);
  }
  json doc;
  doc["id_patient"] = labels.id_patient;
  if (labels.jaw != Jaw::kUnknown) doc["jaw"] = labels.jaw == Jaw::kUpper ? "upper" : "lower";
  doc["labels"] = labels.labels;
  doc["instances"] = instances;
  write_file_atomically(path, doc.dump());
}

void check_labels_match(const ToothLabels& labels, const Mesh& mesh, const std::string& labels_name,
                        const std::string& mesh_name) {
  if (labels.labels.size() != mesh.positions.size()) {
    throw InvalidInput(
        fmt::format("{} has {} labels but {} has {} vertices: the labels belong to another mesh", labels_name,
                    labels.labels.size(), mesh_name, mesh.positions.size()));
  }
  if (!labels.instances.empty() && labels.instances.size() != labels.labels.size()) {
    throw InvalidInput(fmt::format("{}: {} instances for {} labels", labels_name, labels.instances.size(),
                                   labels.labels.size()));
  }
  for (size_t i = 0; i < labels.labels.size(); ++i) {
    if (!is_valid_fdi(labels.labels[i])) {
      throw InvalidInput(
          fmt::format("{}: vertex {} has label {}, not an FDI number", labels_name, i, labels.labels[i]));
    }
  }
}

}  // namespace orthoset
