// Wavefront OBJ, geometry only: `v x y z [w]` and the common `v x y z r g b` colour extension
// (colours 0-1), `f` with the forms `v`, `v/vt`, `v//vn`, `v/vt/vn`, 1-based or negative (relative)
// indices, polygons triangulated as fans (v0, vi, vi+1). `vt`, `vn` (per-corner in OBJ, so not per
// vertex), groups, materials, lines and points are read past. Lines ending in '\' continue.
// Errors: FormatError naming `name` with the line number.
#pragma once

#include <string>
#include <string_view>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// True when the buffer's first statements are OBJ statements (v, vt, vn, f, o, g, #, mtllib, ...).
bool looks_like_obj(std::string_view data);

Mesh read_obj(std::string_view data, const std::string& name);

/// OBJ text: `v x y z` (shortest text that reads back to the same double), with `r g b` when the
/// mesh has colours, `vn` and `f a//a b//b c//c` when it has normals, else `f a b c`.
std::string write_obj(const Mesh& mesh);

}  // namespace orthoset
