// Internal to the io module: the checks every reader applies to what it parsed.
#pragma once

#include <string>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset::io_detail {

/// Throws FormatError naming `name` when the mesh has no faces, a non-finite coordinate, a face index
/// out of range, or attribute arrays of the wrong length.
void check_read_mesh(const Mesh& mesh, const std::string& name);

}  // namespace orthoset::io_detail
