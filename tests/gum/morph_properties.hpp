// Shared property checks of the gum morphs (issue 6, "Quality, tested as properties").
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "orthoset/gum/border_feasibility.hpp"
#include "orthoset/gum/gum_morph.hpp"
#include "orthoset/gum/morph_quality.hpp"
#include "orthoset/gum/rbf_morph.hpp"
#include "orthoset/teeth/poses.hpp"
#include "orthoset/teeth/solid_check.hpp"
#include "orthoset/teeth/tooth_frame.hpp"
#include "test_support.hpp"

namespace orthoset::test {

/// A clinical movement in the tooth's own frame: translation (mm) along (mesial, buccal, occlusal) and
/// rotation (degrees) about (mesial = torque, buccal = tip, occlusal = rotation), about the tooth origin.
/// Built from std::arrays so that an omitted or `{}` part is zero: a braced `{}` Eigen vector is left
/// UNINITIALISED by Eigen (this once turned "rotation 20°" into a random motion in these tests).
struct LocalMove {
  LocalMove(std::string n, std::array<double, 3> s = {}, std::array<double, 3> t = {})
      : name(std::move(n)), shift(s[0], s[1], s[2]), turn(t[0], t[1], t[2]) {}
  std::string name;
  Vec3 shift;
  Vec3 turn;
};

inline Eigen::Isometry3d to_motion(const ToothFrame& f, const LocalMove& m) {
  const Eigen::Matrix3d axes = f.axes();
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 3; ++k) {
    if (m.turn[k] != 0) r = Eigen::AngleAxisd(m.turn[k] * M_PI / 180, axes.col(k)).toRotationMatrix() * r;
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = r;
  out.translation() = f.origin - r * f.origin + axes * m.shift;
  return out;
}

/// The single-tooth movements of the tests: 3 mm buccal, lingual, extrusion, intrusion; 20° torque,
/// tip and rotation; and combinations (2 mm + 2 mm with 15°, and 3 mm combined with 20°).
inline std::vector<LocalMove> clinical_moves() {
  return {{"buccal 3 mm", {0, 3, 0}, {}},
          {"lingual 3 mm", {0, -3, 0}, {}},
          {"extrusion 3 mm", {0, 0, 3}, {}},
          {"intrusion 3 mm", {0, 0, -3}, {}},
          {"torque 20°", {}, {20, 0, 0}},
          {"tip 20°", {}, {0, 20, 0}},
          {"rotation 20°", {}, {0, 0, 20}},
          {"buccal 2 + extrusion 2 + torque -15°", {0, 2, 2}, {-15, 0, 0}},
          {"lingual 3 + tip 20° + rotation 10°", {0, -3, 0}, {0, 20, 10}}};
}

/// Number of intersecting face pairs of the moved arch surface that involve at least one gum face.
inline int gum_self_intersections(const Mesh& arch, const ArchParts& parts, const std::vector<Vec3>& moved) {
  Mesh m;
  m.positions = moved;
  m.faces = arch.faces;
  int n = 0;
  for (const auto& [a, b] : self_intersecting_faces(m)) {
    n += parts.face_label[static_cast<size_t>(a)] == 0 || parts.face_label[static_cast<size_t>(b)] == 0;
  }
  return n;
}

/// The seam is closed exactly: every tooth vertex (margins included) is where its tooth's motion puts it.
inline double seam_error(const Mesh& arch, const ArchParts& parts,
                         const std::vector<Eigen::Isometry3d>& motions, const std::vector<Vec3>& moved) {
  double worst = 0;
  for (size_t v = 0; v < arch.positions.size(); ++v) {
    const int t = parts.vertex_tooth[v];
    if (t < 0) continue;
    worst = std::max(worst, (moved[v] - motions[static_cast<size_t>(t)] * arch.positions[v]).norm());
  }
  return worst;
}

/// The synthetic arch cut as is, its RBF morph, tooth 23 (beside the border x = 32 mm) and the band e = b - m
/// of the (margin point m, fixed border point b) pair that a move of 23 toward that border presses hardest:
/// moving 23 by s e passes that pair by exactly s (border_feasibility.hpp).
struct BorderBandCase {
  Mesh mesh;
  ArchParts parts;
  GumWeights weights;
  size_t tooth = 0;
  BorderPass pair;  ///< the pair under a unit move along +x
  Vec3 band = Vec3::Zero();
};
inline BorderBandCase border_band_case(const Mesh& mesh, const std::vector<int>& labels) {
  BorderBandCase c;
  c.mesh = mesh;
  c.parts = extract_parts(mesh, labels);
  while (c.parts.teeth[c.tooth].fdi != 23) ++c.tooth;
  c.weights = rbf_gum_weights(mesh, c.parts);
  Eigen::Isometry3d toward = Eigen::Isometry3d::Identity();
  toward.translation() = Vec3(1, 0, 0);
  c.pair = BorderFeasibility(mesh, c.parts, c.weights).tooth_pass(static_cast<int>(c.tooth), toward);
  if (c.pair.border_vertex >= 0) {
    c.band = mesh.positions[static_cast<size_t>(c.pair.border_vertex)] -
             mesh.positions[static_cast<size_t>(c.pair.margin_vertex)];
  }
  return c;
}

}  // namespace orthoset::test
