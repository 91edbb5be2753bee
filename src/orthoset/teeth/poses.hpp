// Tooth poses: rigid motions by FDI number, as `orthoset deform` and `orthoset collide` read them.
//
// JSON form (mm, degrees, scan coordinates):
//   {"teeth": {"11": {"translation": [x, y, z], "axis": [ux, uy, uz], "angle_deg": a,
//                     "pivot": [px, py, pz]}, ...}}
// A point p moves to  c + R(a)(p - c) + translation,  R(a) the rotation by a degrees about the unit
// axis (right-hand rule), c the pivot. Every key is optional: translation defaults to 0, angle to 0,
// the pivot to the tooth's own centre (the origin of its tooth frame, see tooth_frame.hpp); an axis is
// required when the angle is not 0. A tooth not named stays put.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct ToothMotion {
  Vec3 translation = Vec3::Zero();  ///< mm
  Vec3 axis = Vec3::UnitZ();        ///< rotation axis (any length > 0; normalised on use)
  double angle_deg = 0.0;           ///< degrees, right-hand rule about `axis`
  std::optional<Vec3> pivot;        ///< mm; absent = the tooth's centre

  /// The motion as an isometry, using `default_pivot` (mm) when `pivot` is absent.
  Eigen::Isometry3d to_isometry(const Vec3& default_pivot) const;
};

/// FDI number -> motion.
using ToothPoses = std::map<int, ToothMotion>;

/// Throws FormatError (naming the file) on malformed JSON, a missing "teeth" object, keys that are not
/// valid permanent or primary FDI numbers, vectors that are not three finite numbers, a zero axis with
/// a non-zero angle, or an unknown key in a motion.
ToothPoses read_poses(const std::filesystem::path& path);
ToothPoses parse_poses(const std::string& json_text, const std::string& name);
/// Atomic write of the same form.
void write_poses(const ToothPoses& poses, const std::filesystem::path& path);

}  // namespace orthoset
