// Basic measures of a triangle mesh (mm, mm², mm³).
#pragma once

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

BoundingBox bounding_box(const Mesh& mesh);
double face_area(const Mesh& mesh, int f);
double surface_area(const Mesh& mesh);
/// Signed volume enclosed by the faces (divergence theorem); positive for a closed, outward-oriented
/// surface. Meaningless for open surfaces.
double enclosed_volume(const Mesh& mesh);
/// Unit face normal (zero vector for a degenerate face).
Vec3 face_normal(const Mesh& mesh, int f);
/// Area-weighted unit vertex normals, one per vertex.
std::vector<Vec3> vertex_normals(const Mesh& mesh);
/// Mean edge length (mm); 0 for an empty mesh.
double mean_edge_length(const Mesh& mesh);

}  // namespace orthoset
