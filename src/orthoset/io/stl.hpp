// STL: binary and ASCII, told apart by content. Binary STL is an 80-byte header, a uint32 triangle
// count and 50 bytes per triangle; a file is binary when 84 + 50 * count equals its size, or when it
// does not start with "solid", or when its first bytes hold non-text bytes (binary files whose header
// happens to start with "solid"). Normals and attribute bytes are ignored (recomputed from geometry).
// Corners are welded by weld_points (see weld.hpp) with ReadOptions::weld_tolerance.
// Errors: FormatError naming `name` (truncated, count contradicting the size, non-finite coordinates,
// facets without 3 vertices, no triangles).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "orthoset/io/mesh_io.hpp"

namespace orthoset {

/// kStlBinary or kStlAscii for a buffer that is an STL by the rules above; kUnknown otherwise.
MeshFormat detect_stl(std::string_view data);
/// The same from the first bytes of a file (at least 1 KB when the file has them) and its size.
MeshFormat detect_stl(std::string_view head, std::uint64_t file_size);

/// True when the first kilobyte holds control bytes (other than whitespace): not a text format.
bool looks_binary(std::string_view data);

Mesh read_stl(std::string_view data, const std::string& name, const ReadOptions& options = {});

/// Binary STL with facet normals computed from the corners (zero for degenerate faces).
std::string write_stl_binary(const Mesh& mesh);

}  // namespace orthoset
