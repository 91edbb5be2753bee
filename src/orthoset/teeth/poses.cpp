#include "orthoset/teeth/poses.hpp"

#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

Vec3 read_vec3(const nlohmann::json& j, const std::string& name, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw FormatError(name, what + " must be an array of three numbers");
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const auto& x = j[static_cast<size_t>(i)];
    if (!x.is_number()) throw FormatError(name, what + " must be an array of three numbers");
    v[i] = x.get<double>();
    if (!std::isfinite(v[i])) throw FormatError(name, what + " has a non-finite component");
  }
  return v;
}

nlohmann::json vec_json(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

}  // namespace

Eigen::Isometry3d ToothMotion::to_isometry(const Vec3& default_pivot) const {
  const Vec3 c = pivot.value_or(default_pivot);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (angle_deg != 0.0) r = Eigen::AngleAxisd(angle_deg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = r;
  m.translation() = c - r * c + translation;
  return m;
}

ToothPoses parse_poses(const std::string& json_text, const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(name, std::string("is not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("teeth") || !j["teeth"].is_object()) {
    throw FormatError(name, "needs an object \"teeth\" mapping FDI numbers to motions");
  }
  ToothPoses poses;
  for (const auto& [key, m] : j["teeth"].items()) {
    int fdi = 0;
    try {
      size_t used = 0;
      fdi = std::stoi(key, &used);
      if (used != key.size()) fdi = 0;
    } catch (const std::exception&) {
      fdi = 0;
    }
    if (fdi == 0 || !is_valid_fdi(fdi))
      throw FormatError(name, fmt::format("\"{}\" is not an FDI tooth number", key));
    if (!m.is_object()) throw FormatError(name, fmt::format("the motion of tooth {} must be an object", key));
    ToothMotion motion;
    bool has_axis = false;
    for (const auto& [k, v] : m.items()) {
      const std::string what = fmt::format("tooth {} \"{}\"", key, k);
      if (k == "translation") {
        motion.translation = read_vec3(v, name, what);
      } else if (k == "axis") {
        motion.axis = read_vec3(v, name, what);
        has_axis = true;
      } else if (k == "pivot") {
        motion.pivot = read_vec3(v, name, what);
      } else if (k == "angle_deg") {
        if (!v.is_number() || !std::isfinite(v.get<double>()))
          throw FormatError(name, what + " must be a number");
        motion.angle_deg = v.get<double>();
      } else {
        throw FormatError(name, fmt::format("tooth {} has an unknown key \"{}\"", key, k));
      }
    }
    if (motion.angle_deg != 0.0 && (!has_axis || motion.axis.norm() < 1e-12)) {
      throw FormatError(name, fmt::format("tooth {} rotates by {} degrees but has no non-zero \"axis\"", key,
                                          motion.angle_deg));
    }
    poses[fdi] = motion;
  }
  return poses;
}

ToothPoses read_poses(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot be opened for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_poses(ss.str(), path.string());
}

void write_poses(const ToothPoses& poses, const std::filesystem::path& path) {
  nlohmann::json teeth = nlohmann::json::object();
  for (const auto& [fdi, m] : poses) {
    nlohmann::json jm = {
        {"translation", vec_json(m.translation)}, {"axis", vec_json(m.axis)}, {"angle_deg", m.angle_deg}};
    if (m.pivot) jm["pivot"] = vec_json(*m.pivot);
    teeth[std::to_string(fdi)] = jm;
  }
  const nlohmann::json j = {{"teeth", teeth}};
  auto tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path, "cannot be opened for writing");
    out << j.dump(2) << "\n";
    if (!out) throw IoError(path, "could not be written");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(path, "could not be renamed into place: " + ec.message());
}

}  // namespace orthoset
