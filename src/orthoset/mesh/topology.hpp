// Connectivity of an indexed triangle mesh, built on demand from a Mesh and immutable afterwards.
//
// Undirected edges are numbered 0..num_edges()-1. For each edge we keep its two end vertices and the
// faces using it (1 = boundary, 2 = interior manifold, >2 = non-manifold). Per vertex the one-ring
// neighbours and incident faces are stored in compressed (CSR) arrays. Cost: O(F) to build (counting
// sorts; a small sort per vertex), ~100 bytes per face. Rebuild after any change of Mesh::faces.
#pragma once

#include <span>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

class MeshTopology {
 public:
  explicit MeshTopology(const Mesh& mesh);

  int num_vertices() const noexcept { return num_vertices_; }
  int num_faces() const noexcept { return static_cast<int>(face_edges_.size()); }
  int num_edges() const noexcept { return static_cast<int>(edge_vertices_.size()); }

  /// The two vertices of edge e (smaller index first).
  std::array<int, 2> edge_vertices(int e) const { return edge_vertices_[static_cast<size_t>(e)]; }
  /// Faces incident to edge e.
  std::span<const int> edge_faces(int e) const { return row(edge_face_offsets_, edge_face_list_, e); }
  /// Edge k (0..2) of face f: the edge from corner k to corner (k+1)%3.
  int face_edge(int f, int k) const { return face_edges_[static_cast<size_t>(f)][static_cast<size_t>(k)]; }
  /// Face across edge k of face f; -1 on a boundary or non-manifold edge.
  int face_neighbor(int f, int k) const;
  /// Vertices sharing an edge with v (sorted ascending).
  std::span<const int> vertex_neighbors(int v) const {
    return row(vertex_neighbor_offsets_, vertex_neighbor_list_, v);
  }
  /// Faces incident to v (ascending).
  std::span<const int> vertex_faces(int v) const { return row(vertex_face_offsets_, vertex_face_list_, v); }

  bool is_boundary_edge(int e) const { return edge_faces(e).size() == 1; }
  /// Whether v is an end of a boundary edge.
  bool is_boundary_vertex(int v) const { return boundary_vertex_[static_cast<size_t>(v)] != 0; }

 private:
  static std::span<const int> row(const std::vector<int>& offsets, const std::vector<int>& list, int i) {
    const auto b = static_cast<size_t>(offsets[static_cast<size_t>(i)]);
    return {list.data() + b, static_cast<size_t>(offsets[static_cast<size_t>(i) + 1]) - b};
  }
  int num_vertices_ = 0;
  std::vector<std::array<int, 2>> edge_vertices_;
  std::vector<int> edge_face_offsets_, edge_face_list_;
  std::vector<std::array<int, 3>> face_edges_;
  std::vector<int> vertex_neighbor_offsets_, vertex_neighbor_list_;
  std::vector<int> vertex_face_offsets_, vertex_face_list_;
  std::vector<char> boundary_vertex_;  // per vertex: 1 on a boundary edge
};

/// Boundary loops as ordered vertex cycles, each following the orientation of its faces. Only
/// manifold boundary vertices are followed; a loop through a non-manifold vertex is split there.
std::vector<std::vector<int>> boundary_loops(const Mesh& mesh, const MeshTopology& topo);

/// Connected components over faces sharing an edge: component id per face, and their count.
struct Components {
  std::vector<int> face_component;  ///< per face, 0..count-1, largest component first
  int count = 0;
};
Components connected_components(const MeshTopology& topo);

/// What is wrong (or right) with a mesh's topology.
struct ManifoldReport {
  int boundary_edges = 0;         ///< edges with one face
  int non_manifold_edges = 0;     ///< edges with three or more faces
  int non_manifold_vertices = 0;  ///< vertices whose faces form more than one fan
  int inconsistent_edges = 0;     ///< interior edges whose two faces traverse it in the same direction
  int boundary_loops = 0;
  int components = 0;
  int isolated_vertices = 0;  ///< referenced by no face
  int degenerate_faces = 0;   ///< repeated vertex index or zero area
  bool is_manifold() const noexcept { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
  bool is_oriented() const noexcept { return inconsistent_edges == 0; }
  bool is_closed() const noexcept { return boundary_edges == 0; }
  /// Closed, manifold and consistently oriented: encloses a volume.
  bool is_watertight() const noexcept { return is_manifold() && is_oriented() && is_closed(); }
};
ManifoldReport manifold_report(const Mesh& mesh, const MeshTopology& topo);
inline ManifoldReport manifold_report(const Mesh& mesh) {
  return manifold_report(mesh, MeshTopology(mesh));
}

}  // namespace orthoset
