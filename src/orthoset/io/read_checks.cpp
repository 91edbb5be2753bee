#include "orthoset/io/read_checks.hpp"

#include <fmt/format.h>

#include "orthoset/mesh/error.hpp"

namespace orthoset::io_detail {

void check_read_mesh(const Mesh& mesh, const std::string& name) {
  if (mesh.faces.empty()) {
    throw FormatError(name, fmt::format("the mesh is empty (no faces; {} vertices)", mesh.positions.size()));
  }
  const int n = mesh.num_vertices();
  for (int i = 0; i < n; ++i) {
    const Vec3& p = mesh.positions[static_cast<size_t>(i)];
    if (!p.allFinite()) {
      throw FormatError(
          name, fmt::format("vertex {} has a non-finite coordinate ({}, {}, {})", i, p.x(), p.y(), p.z()));
    }
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int v : mesh.faces[f]) {
      if (v < 0 || v >= n) {
        throw FormatError(
            name,
            fmt::format("face {} references vertex {}, out of range (the file has {} vertices)", f, v, n));
      }
    }
  }
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size()) {
    throw FormatError(name, fmt::format("{} colours for {} vertices", mesh.colors.size(), n));
  }
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
    throw FormatError(name, fmt::format("{} normals for {} vertices", mesh.normals.size(), n));
  }
}

}  // namespace orthoset::io_detail
