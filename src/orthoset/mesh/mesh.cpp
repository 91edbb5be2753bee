#include "orthoset/mesh/mesh.hpp"

#include <fmt/format.h>

#include "orthoset/mesh/error.hpp"

namespace orthoset {

void validate(const Mesh& mesh, const std::string& what) {
  const int n = mesh.num_vertices();
  for (int i = 0; i < n; ++i) {
    if (!mesh.positions[static_cast<size_t>(i)].allFinite()) {
      throw InvalidInput(fmt::format("{}: vertex {} has a non-finite coordinate", what, i));
    }
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces[static_cast<size_t>(f)][static_cast<size_t>(k)];
      if (v < 0 || v >= n) {
        throw InvalidInput(
            fmt::format("{}: face {} references vertex {} but the mesh has {} vertices", what, f, v, n));
      }
    }
  }
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size()) {
    throw InvalidInput(fmt::format("{}: {} colours for {} vertices", what, mesh.colors.size(), n));
  }
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
    throw InvalidInput(fmt::format("{}: {} normals for {} vertices", what, mesh.normals.size(), n));
  }
}

}  // namespace orthoset
