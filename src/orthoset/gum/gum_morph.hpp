// The gum morph evaluated at interactive rates: every deformation method of this module reduces to
// per-vertex blend weights, precomputed once per segmentation, and one update is a sparse blend.
//
// Why this form: each tooth T moves rigidly, x -> M_T x, and every method here (RBF interpolation,
// harmonic and biharmonic extension) is LINEAR in the prescribed anchor displacements
// d = (M_T - [I|0]) [q; 1]. So the displacement of a free gum vertex v is exactly
//     u(v) = sum_T (M_T - [I|0]) g_{v,T},   g_{v,T} in R^4,
// where g_{v,T} is the method's response at v to the anchors of T carrying their own homogeneous
// coordinates [q; 1]. The g are computed once (rbf_morph.hpp, harmonic_morph.hpp); an update costs
// 12 multiply-adds per (vertex, nearby tooth) pair, with no solve. Weights below `tolerance` of their
// effect on a 3 mm / 20° motion are dropped, so a vertex only blends the few teeth near it.
//
// Vertex roles: tooth vertices (crown faces, margins included) move rigidly with their tooth, so the
// seam between crown and gum is the same vertex and stays closed exactly; free gum vertices blend;
// fixed gum vertices (border of an open scan, gum far from every tooth) stay put.
#pragma once

#include <array>
#include <functional>
#include <span>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset {

/// Per-vertex blend weights of the free gum vertices (CSR).
struct GumWeights {
  Vec3 origin = Vec3::Zero();           ///< mm; the g are expressed relative to this point
  std::vector<int> vertex;              ///< arch vertex index of each free gum vertex
  std::vector<int> offsets;             ///< entries of free vertex i: offsets[i] .. offsets[i+1]-1
  std::vector<int> tooth;               ///< per entry: index into ArchParts::teeth
  std::vector<std::array<float, 4>> g;  ///< per entry: g_{v,T} (mm, mm, mm, 1), relative to origin
  size_t num_entries() const noexcept { return tooth.size(); }

  /// Local border release (rbf_morph.hpp, RbfMorphOptions::border_release_distance; empty = none): per tooth
  /// T, the change of T's g at each vertex when the fixed scan border near T's margin follows T. Tooth T's
  /// entries are release_offsets[T] .. release_offsets[T+1]-1; the first release_border_count[T] of them are
  /// scan border vertices (the cut edge that the release moves), the others gum vertices.
  std::vector<int> release_offsets;
  std::vector<int> release_border_count;
  std::vector<int> release_vertex;
  std::vector<std::array<float, 4>> release_g;  ///< per entry: delta g (mm, mm, mm, 1), relative to origin
  bool has_release() const noexcept { return !release_vertex.empty(); }
};

/// Per vertex: 1 on the scan border (an edge with one face), 2 when no face uses it, else 0. O(F log F)
/// (a parallel sort of the edges); the set-up steps of the gum take it computed once (their options'
/// border_flags) or compute it themselves.
std::vector<char> scan_border_flags(const Mesh& arch);

/// Gathers per-tooth responses into GumWeights, dropping entries whose displacement under any motion
/// of at most 3 mm and 20° is below `tolerance` (mm). `response(i, g)` writes g_{v,T} for free vertex i
/// into g[4T .. 4T+3] (g has 4 * num_teeth entries, zeroed). Called in parallel (TBB) for different i.
using ResponseFn = std::function<void(size_t i, double* g)>;
GumWeights gather_weights(const Vec3& origin, std::vector<int> free_vertices, int num_teeth, double tolerance,
                          const ResponseFn& response);

/// The precomputed morph of one segmented arch. Thread-compatible: apply() is const and reentrant.
class GumMorph {
 public:
  static constexpr int kMaxTeeth = 64;

  /// Throws InvalidInput when the parts do not belong to `arch` or there are more than kMaxTeeth teeth.
  GumMorph(const Mesh& arch, const ArchParts& parts, GumWeights weights);

  int num_teeth() const noexcept { return num_teeth_; }
  int num_vertices() const noexcept { return static_cast<int>(rest_.size()); }
  int num_free_gum_vertices() const noexcept { return static_cast<int>(weights_.vertex.size()); }
  const GumWeights& weights() const noexcept { return weights_; }

  /// Writes every arch vertex position for the tooth motions `motions` (one per tooth, ArchParts order)
  /// into `positions` (num_vertices() entries). Runs in parallel (TBB), never throws, allocates nothing
  /// of its own; a size mismatch leaves `positions` untouched and returns false.
  bool apply(std::span<const Eigen::Isometry3d> motions, std::span<Vec3> positions) const noexcept;

  /// Adds `share` (0..1) of tooth t's border release under motion m (GumWeights::release_*) to `positions`
  /// (after apply()): the fixed border near t's margin and the gum between follow t. Serial; never throws or
  /// allocates; O(release entries of t). A bad tooth or size does nothing.
  void add_border_release(int t, const Eigen::Isometry3d& m, double share,
                          std::span<Vec3> positions) const noexcept;
  /// The scan border vertices that tooth t's release moves (empty without a release).
  std::span<const int> release_border(int t) const noexcept;
  /// Every vertex that tooth t's release moves: its scan border vertices first, then the gum between.
  std::span<const int> release_vertices(int t) const noexcept;

 private:
  int num_teeth_ = 0;
  Vec3 origin_ = Vec3::Zero();
  std::vector<Vec3> rest_;         ///< arch positions (mm)
  std::vector<int> vertex_tooth_;  ///< tooth index or -1
  std::vector<int> free_row_;      ///< per vertex: row in weights_ or -1
  GumWeights weights_;
};

}  // namespace orthoset
