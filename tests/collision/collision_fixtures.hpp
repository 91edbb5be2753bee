// Shared fixtures of the collision tests (header-only: only *_test.cpp files are compiled).
// Synthetic closed tooth-like solids, teeth cut out of the shared scans by their labels, random poses
// and the FCL reference (FCL 0.7, libfcl-dev; declared here, defined in fcl_reference_test.cpp).
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <nlohmann/json.hpp>
#include "orthoset/collision/bvh.hpp"
#include "orthoset/collision/rigid_motion.hpp"
#include "orthoset/collision/tooth_solids.hpp"
#include "test_support.hpp"

namespace orthoset::test {

/// Closed star-shaped "tooth": an icosphere scaled to (sx, sy, sz) with cusp-like bumps (mm).
inline Mesh synthetic_tooth(int subdivisions, const Vec3& scale, double bumps = 0.12,
                            const Vec3& center = Vec3::Zero()) {
  Mesh m = icosphere(subdivisions, 1.0);
  for (Vec3& p : m.positions) {
    const double theta = std::atan2(p.y(), p.x());
    const double phi = std::acos(std::clamp(p.z(), -1.0, 1.0));
    const double r = 1.0 + bumps * std::sin(3.0 * theta) * std::sin(2.0 * phi) * (p.z() > 0 ? 1.0 : 0.3);
    p = center + (r * p).cwiseProduct(scale);
  }
  return m;
}

/// Reads the shared scans' PLY form (binary little endian, float x y z, uchar-int face lists). The io
/// module's general reader is not used so that these tests do not depend on it.
inline Mesh read_scan_ply(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  size_t nv = 0, nf = 0;
  while (std::getline(in, line) && line != "end_header") {
    if (line.rfind("element vertex", 0) == 0) nv = std::stoul(line.substr(15));
    if (line.rfind("element face", 0) == 0) nf = std::stoul(line.substr(13));
  }
  Mesh m;
  m.positions.resize(nv);
  for (size_t i = 0; i < nv; ++i) {
    float xyz[3];
    in.read(reinterpret_cast<char*>(xyz), sizeof xyz);
    m.positions[i] = Vec3(xyz[0], xyz[1], xyz[2]);
  }
  m.faces.resize(nf);
  for (size_t i = 0; i < nf; ++i) {
    unsigned char n = 0;
    in.read(reinterpret_cast<char*>(&n), 1);
    int idx[3];
    in.read(reinterpret_cast<char*>(idx), sizeof idx);
    m.faces[i] = {idx[0], idx[1], idx[2]};
  }
  if (!in) m = Mesh{};
  return m;
}

/// Per-vertex FDI labels of a Teeth3DS JSON file.
inline std::vector<int> read_scan_labels(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in).at("labels").get<std::vector<int>>();
}

/// Teeth of one labelled scan by FDI (empty when the shared data is absent).
inline std::map<int, Mesh> scan_teeth(const std::string& id) {
  std::map<int, Mesh> teeth;
  const auto dir = scans_dir();
  if (dir.empty()) return teeth;
  const Mesh scan = read_scan_ply(dir / (id + ".ply"));
  const std::vector<int> labels = read_scan_labels(dir / (id + ".json"));
  if (scan.empty() || labels.size() != scan.positions.size()) return teeth;
  for (auto& [fdi, t] : cut_by_labels(scan, labels))
    if (t.num_faces() >= 50) teeth.emplace(fdi, std::move(t));
  return teeth;
}

/// Uniformly random rotation (quaternion from normal deviates).
inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

/// Random pose placing body B's box centre near body A's (within `spread` mm), random orientation.
inline Pose random_pose_near(std::mt19937& rng, const Vec3& center_a, const Vec3& center_b, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  Pose p;
  p.rotation = random_rotation(rng);
  p.translation = center_a + Vec3(u(rng), u(rng), u(rng)) - p.rotation * center_b;
  return p;
}

/// The FCL reference (FCL 0.7, BVHModel<OBBRSSd>): defined in fcl_reference_test.cpp, the only test
/// file that includes FCL's headers (they are slow to compile).
struct FclModel;

std::shared_ptr<FclModel> fcl_model(const Mesh& m);
double fcl_distance(const FclModel& a, const Pose& pa, const FclModel& b, const Pose& pb);
/// *pairs (when given) receives every intersecting face pair.
bool fcl_collide(const FclModel& a, const Pose& pa, const FclModel& b, const Pose& pb,
                 std::vector<std::pair<int, int>>* pairs = nullptr);

}  // namespace orthoset::test

namespace orthoset::test {

/// Rotation by `deg` about a random axis through `center`, then a random shift within ±shift mm,
/// applied to a body at pose `base`.
inline Pose perturbed(std::mt19937& rng, const Pose& base, const Vec3& center, double deg, double shift) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec3 axis(u(rng), u(rng), u(rng));
  if (axis.norm() < 1e-6) axis = Vec3::UnitZ();
  const Eigen::Matrix3d r = rotation_about(axis, u(rng) * deg * M_PI / 180.0);
  const Vec3 c = base.apply(center);
  Pose p;
  p.rotation = r * base.rotation;
  p.translation = c + r * (base.translation - c) + shift * Vec3(u(rng), u(rng), u(rng));
  return p;
}

/// Two meshes of one test case, B placed next to A at pose_b (A at the identity).
struct MeshPair {
  std::string name;
  Mesh a, b;
  Pose pose_b;
};

inline Vec3 mesh_center(const Mesh& m) {
  BoundingBox box;
  for (const Vec3& p : m.positions) box.extend(p);
  return box.center();
}

/// Lower tooth `lower` turned to face upper tooth `upper` (occlusal axes opposite) and moved along the
/// occlusal axis until its distance to it is `gap` mm: an antagonist pair.
template <class DistanceFn>
inline Pose place_antagonist(const Mesh& upper, const Mesh& lower, const Vec3& occlusal, double gap,
                             DistanceFn dist) {
  const Vec3 cu = mesh_center(upper), cl = mesh_center(lower);
  const Vec3 side = occlusal.unitOrthogonal();
  Pose p;
  p.rotation = rotation_about(side, M_PI);  // lower crowns now point against `occlusal`
  auto at = [&](double s) {
    Pose q = p;
    q.translation = cu - p.rotation * cl + s * occlusal;
    return q;
  };
  double lo = 0.0, hi = 30.0;  // distance(at(0)) == 0 (centres together), at(30) far
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (dist(at(mid)) > gap ? hi : lo) = mid;
  }
  return at(hi);
}

}  // namespace orthoset::test
