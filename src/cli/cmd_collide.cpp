// orthoset collide: time of first contact between two meshes, B moving by a rigid motion, or between
// every pair of teeth of a case moving from one set of tooth poses to another.
//   orthoset collide A.stl B.stl --motion M.json [--gap MM] [--tolerance MM] [--json]
//   orthoset collide CASE --poses A --to B [--gap MM] [--tolerance MM] [--json]
// A and B: a tooth-poses JSON file ({"teeth": {"11": {"translation", "axis", "angle_deg", "pivot"}}}),
// the name of a document of the case holding one (e.g. tooth_poses), or `scan` (teeth as scanned).
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "commands.hpp"
#include "orthoset/caseio/case.hpp"
#include "orthoset/collision/broad_phase.hpp"
#include "orthoset/collision/distance.hpp"
#include "orthoset/collision/time_of_contact.hpp"
#include "orthoset/collision/tooth_solids.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/teeth/poses.hpp"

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

nlohmann::json read_json(const std::filesystem::path& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw IoError(path, std::string("cannot open the ") + what + ".");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, std::string("the ") + what + " is not valid JSON: " + e.what());
  }
}

RigidMotion motion_from_json(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object()) throw FormatError(path, "a motion must be a JSON object.");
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

RigidMotion read_motion(const std::string& path) {
  return motion_from_json(read_json(path, "motion file"), path);
}

// ---- case form --------------------------------------------------------------------------------------
// The case is loaded and validated by caseio (docs/cases.md); every labelled arch gives its teeth, cut
// out as the faces whose three corners carry the tooth's label. Poses are the tooth-poses form of
// teeth/poses.hpp, with the same default pivot as `orthoset deform`: the crown's area centroid (the
// origin of its tooth frame).

struct CaseTooth {
  int fdi = 0;
  Mesh crown;
  Vec3 centre = Vec3::Zero();  ///< mm, area centroid of the crown surface
};

Vec3 area_centroid(const Mesh& m) {
  Vec3 sum = Vec3::Zero();
  double area = 0.0;
  for (const Face& f : m.faces) {
    const Vec3 &a = m.positions[static_cast<size_t>(f[0])], &b = m.positions[static_cast<size_t>(f[1])],
               &c = m.positions[static_cast<size_t>(f[2])];
    const double w = 0.5 * (b - a).cross(c - a).norm();
    sum += w * (a + b + c) / 3.0;
    area += w;
  }
  return area > 0.0 ? Vec3(sum / area) : Vec3::Zero();
}

std::vector<CaseTooth> case_teeth(const std::filesystem::path& folder, const Case& c) {
  std::vector<CaseTooth> teeth;
  for (const std::optional<ArchData>* arch : {&c.upper, &c.lower}) {
    if (!*arch || !(*arch)->labels) continue;  // not segmented: no teeth
    std::map<int, Mesh> crowns = cut_by_labels((*arch)->scan, (*arch)->labels->labels);
    for (auto& [fdi, crown] : crowns) {
      CaseTooth t{fdi, std::move(crown), Vec3::Zero()};
      t.centre = area_centroid(t.crown);
      teeth.push_back(std::move(t));
    }
  }
  if (teeth.empty())
    throw InvalidInput(folder.string() + ": the case has no segmented arch (run orthoset segment SCAN -o " +
                       folder.string() + ").");
  return teeth;
}

// Tooth poses by FDI ("scan" = as scanned): a file, or a document of the case.
std::map<int, Pose> read_case_poses(const std::filesystem::path& folder, const Case& c,
                                    const std::string& which, const std::vector<CaseTooth>& teeth) {
  std::map<int, Pose> poses;
  if (which == "scan") return poses;
  ToothPoses motions;
  if (std::filesystem::is_regular_file(which)) {
    motions = read_poses(which);
  } else if (const auto it = c.documents.find(which); it != c.documents.end()) {
    motions = parse_poses(it->second.dump(), (folder / ("document " + which)).string());
  } else {
    throw InvalidInput("Tooth poses '" + which + "' are neither a file nor a document of the case " +
                       folder.string() + " (nor 'scan').");
  }
  std::map<int, Vec3> centre;
  for (const CaseTooth& t : teeth) centre[t.fdi] = t.centre;
  for (const auto& [fdi, m] : motions) {
    const auto it = centre.find(fdi);
    const Eigen::Isometry3d iso = m.to_isometry(it == centre.end() ? Vec3::Zero() : it->second);
    poses[fdi] = Pose{iso.linear(), iso.translation()};
  }
  return poses;
}

// The motion taking a body from pose `from` to pose `to` (both body -> world), rotating about `pivot`
// (world, at pose `from`).
RigidMotion motion_between(const Pose& from, const Pose& to, const Vec3& pivot) {
  const Pose delta = to * from.inverse();
  const Eigen::AngleAxisd aa(delta.rotation);
  RigidMotion m;
  m.axis = aa.axis();
  m.angle_deg = aa.angle() * 180.0 / std::numbers::pi;
  m.pivot = pivot;
  m.translation = delta.rotation * pivot + delta.translation - pivot;
  return m;
}

nlohmann::json to_json(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

nlohmann::json contact_json(const ContactResult& r) {
  return {{"point_a", to_json(r.point_a)},
          {"point_b", to_json(r.point_b)},
          {"normal", to_json(r.normal)},
          {"face_a", r.face_a},
          {"face_b", r.face_b}};
}

void run_case(const std::filesystem::path& folder, const std::string& from, const std::string& to, double gap,
              double tolerance, bool json) {
  const Case c = load_case(folder);
  const std::vector<CaseTooth> teeth = case_teeth(folder, c);
  const std::map<int, Pose> pa = read_case_poses(folder, c, from, teeth);
  const std::map<int, Pose> pb = read_case_poses(folder, c, to, teeth);
  std::vector<std::unique_ptr<Bvh>> bvhs;
  std::vector<MovingBody> bodies;
  for (const CaseTooth& t : teeth) {
    bvhs.push_back(std::make_unique<Bvh>(t.crown));
    const auto ia = pa.find(t.fdi), ib = pb.find(t.fdi);
    const Pose start = ia == pa.end() ? Pose{} : ia->second;
    const Pose end = ib == pb.end() ? Pose{} : ib->second;
    bodies.push_back({bvhs.back().get(), start, motion_between(start, end, start.apply(t.centre))});
  }
  ArchContacts out;
  arch_contacts(bodies, {.gap = gap, .tolerance = tolerance}, out);
  nlohmann::json pairs = nlohmann::json::array();
  for (size_t k = 0; k < out.pairs.size(); ++k) {
    const ContactResult& r = out.results[k];
    const int fa = teeth[static_cast<size_t>(out.pairs[k].a)].fdi,
              fb = teeth[static_cast<size_t>(out.pairs[k].b)].fdi;
    nlohmann::json p = {{"a", fa}, {"b", fb}, {"hit", r.hit}, {"toi", r.hit ? r.toi : 1.0}};
    if (r.hit) {
      p["distance"] = r.distance;
      p["at_start"] = r.at_start;
      p["contact"] = contact_json(r);
    }
    pairs.push_back(p);
    if (!json && r.hit)
      fmt::print("{}-{}: first contact at t = {:.6f}{}, distance {:.4f} mm, at ({:.3f}, {:.3f}, {:.3f})\n",
                 fa, fb, r.toi, r.at_start ? " (at the start)" : "", r.distance, r.point_a.x(), r.point_a.y(),
                 r.point_a.z());
  }
  if (json) {
    fmt::print("{}\n", nlohmann::json{{"teeth", teeth.size()},
                                      {"pairs_checked", out.pairs.size()},
                                      {"hits", out.num_hits},
                                      {"pairs", pairs},
                                      {"gap", gap},
                                      {"tolerance", tolerance}}
                           .dump(2));
  } else {
    fmt::print("{} teeth, {} pairs checked, {} in contact over the step\n", teeth.size(), out.pairs.size(),
               out.num_hits);
  }
}

}  // namespace

void add_collide_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "collide",
      "Time of first contact between two meshes: A stands still, B moves by a rigid motion "
      "over t in [0, 1]");
  struct Args {
    std::vector<std::string> inputs;
    std::string motion, poses, to;
    double gap = 0.0, tolerance = 1e-3;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("inputs", args->inputs,
                  "A B: still and moving mesh (STL, PLY or OBJ; open or closed), or CASE: a case folder")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--poses", args->poses,
                  "Case form: tooth poses at t = 0 (file, case document name, or 'scan')");
  cmd->add_option("--to", args->to, "Case form: tooth poses at t = 1 (file, case document name, or 'scan')");
  cmd->add_option(
      "--motion", args->motion,
      "JSON {\"translation\": [x,y,z], \"axis\": [ux,uy,uz], \"angle_deg\": a, \"pivot\": [px,py,pz]}: "
      "a point p of B is at pivot + R(t*a)(p - pivot) + t*translation");
  cmd->add_option("--gap", args->gap, "Safety gap (mm): contact is the distance reaching it")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tolerance", args->tolerance, "Distance tolerance (mm) of the reported contact")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", args->json, "Print the result as JSON");
  cmd->callback([args] {
    if (args->inputs.size() == 1) {
      if (args->poses.empty() || args->to.empty())
        throw CLI::ValidationError("collide CASE", "the case form needs --poses A and --to B");
      run_case(args->inputs[0], args->poses, args->to, args->gap, args->tolerance, args->json);
      return;
    }
    if (args->motion.empty())
      throw CLI::ValidationError("collide A B", "the two-mesh form needs --motion M.json");
    const RigidMotion motion = read_motion(args->motion);
    const Mesh ma = read_mesh(args->inputs[0]), mb = read_mesh(args->inputs[1]);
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
