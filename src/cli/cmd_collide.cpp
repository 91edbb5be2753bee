// orthoset collide: time of first contact between two meshes, B moving by a rigid motion.
//   orthoset collide A.stl B.stl --motion M.json [--gap MM] [--tolerance MM] [--json]
#include <fmt/core.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "orthoset/collision/distance.hpp"
#include "orthoset/collision/time_of_contact.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset::cli {

namespace {

Vec3 read_vec3(const nlohmann::json& j, const char* key, const Vec3& fallback, const std::string& path) {
  if (!j.contains(key)) return fallback;
  const auto& v = j.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw FormatError(path, fmt::format("\"{}\" must be an array of three numbers.", key));
  Vec3 out(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!out.allFinite()) throw FormatError(path, fmt::format("\"{}\" must be finite.", key));
  return out;
}

RigidMotion read_motion(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot open the motion file.");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, std::string("the motion file is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw FormatError(path, "the motion file must hold a JSON object.");
  RigidMotion m;
  m.translation = read_vec3(j, "translation", m.translation, path);
  m.axis = read_vec3(j, "axis", m.axis, path);
  m.pivot = read_vec3(j, "pivot", m.pivot, path);
  if (j.contains("angle_deg")) {
    if (!j.at("angle_deg").is_number()) throw FormatError(path, "\"angle_deg\" must be a number (degrees).");
    m.angle_deg = j.at("angle_deg").get<double>();
  }
  if (m.angle_deg != 0.0 && m.axis.norm() < 1e-12)
    throw FormatError(path, "\"axis\" must not be zero when \"angle_deg\" is set.");
  m.axis.normalize();
  return m;
}

nlohmann::json to_json(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

}  // namespace

void add_collide_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "collide",
      "Time of first contact between two meshes: A stands still, B moves by a rigid motion "
      "over t in [0, 1]");
  struct Args {
    std::string a, b, motion;
    double gap = 0.0, tolerance = 1e-3;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("A", args->a, "Still mesh (STL, PLY or OBJ; open or closed)")->required();
  cmd->add_option("B", args->b, "Moving mesh (STL, PLY or OBJ; open or closed)")->required();
  cmd->add_option(
         "--motion", args->motion,
         "JSON {\"translation\": [x,y,z], \"axis\": [ux,uy,uz], \"angle_deg\": a, \"pivot\": [px,py,pz]}: "
         "a point p of B is at pivot + R(t*a)(p - pivot) + t*translation")
      ->required();
  cmd->add_option("--gap", args->gap, "Safety gap (mm): contact is the distance reaching it")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tolerance", args->tolerance, "Distance tolerance (mm) of the reported contact")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", args->json, "Print the result as JSON");
  cmd->callback([args] {
    const RigidMotion motion = read_motion(args->motion);
    const Mesh ma = read_mesh(args->a), mb = read_mesh(args->b);
    const Bvh a(ma), b(mb);
    const MovingBody body_a{&a, {}, {}};
    const MovingBody body_b{&b, {}, motion};
    const ContactResult r = time_of_contact(body_a, body_b, {.gap = args->gap, .tolerance = args->tolerance});
    const double d0 = distance(a, Pose{}, b, Pose{}).distance;
    const double d1 = distance(a, Pose{}, b, pose_at(motion, Pose{}, 1.0)).distance;
    if (args->json) {
      nlohmann::json out;
      out["hit"] = r.hit;
      out["toi"] = r.hit ? r.toi : 1.0;
      out["distance_start"] = d0;
      out["distance_end"] = d1;
      out["gap"] = args->gap;
      out["tolerance"] = args->tolerance;
      if (r.hit) {
        out["distance"] = r.distance;
        out["at_start"] = r.at_start;
        out["contact"] = {{"point_a", to_json(r.point_a)},
                          {"point_b", to_json(r.point_b)},
                          {"normal", to_json(r.normal)},
                          {"face_a", r.face_a},
                          {"face_b", r.face_b}};
      } else {
        out["contact"] = nullptr;
      }
      fmt::print("{}\n", out.dump(2));
      return;
    }
    fmt::print("distance at t = 0: {:.4f} mm, at t = 1: {:.4f} mm\n", d0, d1);
    if (!r.hit) {
      fmt::print("no contact over the motion (gap {:.4f} mm)\n", args->gap);
      return;
    }
    fmt::print("first contact at t = {:.6f}{}: distance {:.4f} mm (gap {:.4f}, tolerance {:.4f})\n", r.toi,
               r.at_start ? " (at the start)" : "", r.distance, args->gap, args->tolerance);
    fmt::print(
        "  A face {} at ({:.4f}, {:.4f}, {:.4f}), B face {} at ({:.4f}, {:.4f}, {:.4f}), normal ({:.4f}, "
        "{:.4f}, {:.4f})\n",
        r.face_a, r.point_a.x(), r.point_a.y(), r.point_a.z(), r.face_b, r.point_b.x(), r.point_b.y(),
        r.point_b.z(), r.normal.x(), r.normal.y(), r.normal.z());
  });
}

}  // namespace orthoset::cli
