// The indexed triangle mesh every Orthoset module works on.
//
// Positions are double precision. A full arch spans ~100 mm and scanners resolve ~10 µm, which float
// (24-bit mantissa, ~6 µm at 100 mm) barely holds; continuous collision, RBF solves and CGAL's exact
// predicates all want doubles, and the memory cost is small (300k vertices = 7 MB).
// Units: millimetres, always (the I/O layer checks for metres/inches, see geometry/units.hpp).
//
// Colours and normals are optional: each is either empty or has exactly one entry per vertex.
// Faces index into `positions`; orientation is counter-clockwise seen from outside.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace orthoset {

using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;

/// 8-bit RGB(A) vertex colour, as scanners export it.
struct Color {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Color&, const Color&) = default;
};

struct Mesh {
  std::vector<Vec3> positions;  ///< mm
  std::vector<Face> faces;      ///< CCW triangles, indices into positions
  std::vector<Color> colors;    ///< empty or one per vertex
  std::vector<Vec3> normals;    ///< empty or one unit normal per vertex

  int num_vertices() const noexcept { return static_cast<int>(positions.size()); }
  int num_faces() const noexcept { return static_cast<int>(faces.size()); }
  bool empty() const noexcept { return faces.empty(); }
  bool has_colors() const noexcept { return !colors.empty(); }
  bool has_normals() const noexcept { return !normals.empty(); }
};

/// Axis-aligned bounding box (mm). Empty when min > max.
struct BoundingBox {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const noexcept { return (min.array() > max.array()).any(); }
  Vec3 extent() const { return empty() ? Vec3::Zero() : Vec3(max - min); }
  Vec3 center() const { return 0.5 * (min + max); }
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

/// Throws InvalidInput unless every face index is in range, every position is finite and the optional
/// attribute arrays are empty or sized to the vertex count. `what` names the mesh in the message.
void validate(const Mesh& mesh, const std::string& what = "mesh");

}  // namespace orthoset
