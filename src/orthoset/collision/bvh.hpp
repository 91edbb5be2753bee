// Bounding-volume hierarchy of one rigid solid (a tooth), built once and reused under any pose.
//
// Each node holds an oriented box (OBB) in the body frame and the bounding sphere around the box
// centre. Nodes are split by the surface-area heuristic (BvhSplit). The box orientation is a build choice
// (BoundingVolume): kObb fits it to the principal axes of the node's triangles, kAabb keeps the body axes (an
// AABB tree in the body frame). Both are tested as oriented boxes against the other body, so no refit is
// needed under rigid motion. Measured in bench/collision_bench.cpp (docs/collision.md); kObb is the default.
//
// Triangles are copied in node order (leaf triangles contiguous) with their mesh face index. When
// the mesh is closed and manifold (every edge shared by exactly two faces, consistently oriented),
// angle-weighted pseudo-normals are stored too: they give the sign of the distance to the surface
// (inside/outside) for penetration depth.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "orthoset/collision/triangle_pair.hpp"
#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

enum class BoundingVolume { kObb, kAabb };

/// How a node's triangles are divided between its two children.
enum class BvhSplit {
  /// Surface-area heuristic: of the median cut along each of the node's box axes and the 8 cheapest
  /// cuts of a binned sweep (32 bins of the triangle centroids per axis), the cut whose two children's
  /// fitted boxes have the smallest sum of area times triangle count. Tighter boxes: 20-59% fewer
  /// node-pair bounds per distance query and 20-55% fewer time-of-contact events on the benchmark
  /// teeth than kMedian (docs/collision.md, round 7); builds ~4x slower.
  kSurfaceArea,
  kMedian,  ///< at the median of the centroids along the longest box axis (the rule before round 7)
};

struct BvhOptions {
  BoundingVolume volume = BoundingVolume::kObb;
  int leaf_size = 1;  ///< triangles per leaf (at most)
  BvhSplit split = BvhSplit::kSurfaceArea;
};

/// Support points per node (BvhNode::hull_x; a multiple of 4: the 8-lane bound takes 4 per pair and
/// register).
inline constexpr int kSupportPoints = 8;

struct BvhNode {
  Eigen::Matrix3d axes;  ///< box axes (columns, unit, right-handed) in the body frame
  Vec3 center;           ///< box centre (mm, body frame)
  Vec3 half;             ///< box half extents along the axes (mm)
  double radius = 0.0;   ///< radius of the bounding sphere about `center` (mm)
  int first = 0;  ///< internal node: index of the first child (the second is first + 1); leaf: first triangle
  int count = 0;  ///< leaf: number of triangles (> 0); internal node: 0
  /// Float copies for the float node bound (box_pair.hpp): the rows of `axes` and `half` (mm), each
  /// rounded to nearest and padded with a 0 to 4 lanes. Set by Bvh.
  std::array<std::array<float, 4>, 3> axes_rows_f{};
  std::array<float, 4> half_f{};
  /// Support points (round 10): kSupportPoints points (mm, in the box frame: axesᵀ·(p − center),
  /// float) and `hull_eps` (mm) such that every vertex of the node's triangles lies within hull_eps of
  /// the points' convex hull, so the node's support along a unit direction u (box frame) is at most
  /// max_k u·p_k + hull_eps (the distance bound's support line, box_pair.hpp). Nodes of at most
  /// kSupportTriangles triangles hold points of their triangles (chosen bottom-up, the farthest
  /// first); larger ones their box's corners (eps 0). Set by Bvh.
  std::array<float, kSupportPoints> hull_x{}, hull_y{}, hull_z{};
  float hull_eps = 0.0f;
  bool leaf() const noexcept { return count > 0; }
};

/// Nodes of at most this many triangles hold support points of their triangles (BvhNode::hull_x); larger
/// ones hold their box corners. 32: at 8 and 128 the distance search bounds 9% more / as many node pairs
/// as at 32 (molars at scan resolution, docs/collision.md round 10).
inline constexpr int kSupportTriangles = 32;

/// Which node-pair bound code the queries run (distance, overlap). Both give the same answers; kWidest is the
/// fastest the CPU has.
enum class NodeBoundLanes {
  kWidest,  ///< 8-lane AVX2/FMA where the CPU has them (checked once), else 4-lane SSE
  kFour,    ///< 4-lane SSE always (tests compare the two paths)
};

/// Pseudo-normals of one triangle (unit, outward): the face, its edges k (vertex k -> k+1) and vertices.
struct TriangleNormals {
  Vec3 face;
  std::array<Vec3, 3> edge;
  std::array<Vec3, 3> vertex;
};

class Bvh {
 public:
  /// Builds the hierarchy of `mesh` (validate()d; throws InvalidInput when it is invalid or has no
  /// face). O(n log n).
  explicit Bvh(const Mesh& mesh, const BvhOptions& options = {});

  std::span<const BvhNode> nodes() const noexcept { return nodes_; }
  const BvhNode& root() const noexcept { return nodes_[0]; }
  /// Triangles in node order (body frame, mm).
  std::span<const Triangle> triangles() const noexcept { return triangles_; }
  /// Unit normal of triangles()[i] in the body frame ((v1 − v0) × (v2 − v0) normalised; zero for a
  /// degenerate triangle).
  std::span<const Vec3> face_normals() const noexcept { return face_normals_; }
  /// Mesh face index of triangles()[i].
  int face_id(int i) const noexcept { return face_ids_[static_cast<size_t>(i)]; }
  /// The mesh's vertices (body frame, mm).
  std::span<const Vec3> vertices() const noexcept { return vertices_; }
  /// True when the mesh is closed, manifold and consistently oriented: inside/outside is defined.
  bool closed() const noexcept { return !normals_.empty(); }
  /// Pseudo-normals of triangles()[i]; only when closed().
  const TriangleNormals& normals(int i) const noexcept { return normals_[static_cast<size_t>(i)]; }
  /// Largest depth of a leaf (root = 0): bounds the traversal stacks.
  int depth() const noexcept { return depth_; }
  BoundingVolume volume() const noexcept { return volume_; }

 private:
  std::vector<BvhNode> nodes_;
  std::vector<Triangle> triangles_;
  std::vector<Vec3> face_normals_;
  std::vector<int> face_ids_;
  std::vector<Vec3> vertices_;
  std::vector<TriangleNormals> normals_;
  int depth_ = 0;
  BoundingVolume volume_ = BoundingVolume::kObb;
};

/// Signed distance (mm) from body-frame point p to the surface of a closed() hierarchy: negative
/// inside. *closest receives the closest surface point (body frame). Not closed(): unsigned distance.
double signed_distance(const Bvh& bvh, const Vec3& p, Vec3* closest = nullptr);

}  // namespace orthoset
