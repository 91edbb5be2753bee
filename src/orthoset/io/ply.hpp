// PLY (Stanford polygon file): ASCII, binary little-endian and binary big-endian.
//
// Reads any property order and any of the PLY scalar types (char/int8 .. double/float64) for any
// property: `vertex` x y z (required), nx ny nz (normals, when all three are there), red green blue
// [alpha] (also r g b / diffuse_red ..; integer types are taken as 0-255 (ushort as 0-65535), floats as
// 0-1); `face` with a list named vertex_indices or vertex_index. Polygons are triangulated as fans
// (v0, vi, vi+1), which is exact for the convex polygons scanners write. Other elements and
// properties are skipped. Element counts are checked against the bytes that follow the header before
// anything is allocated. Errors: FormatError naming `name`.
#pragma once

#include <string>
#include <string_view>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// True when the buffer starts with the PLY magic line ("ply").
bool looks_like_ply(std::string_view data);

Mesh read_ply(std::string_view data, const std::string& name);

/// Binary little-endian PLY: positions as float when every coordinate converts to float exactly (as
/// scanner data does), else as double; nx ny nz when the mesh has normals; red green blue (and alpha
/// when some colour is not opaque) as uchar when it has colours; faces as `list uchar int`.
std::string write_ply_binary(const Mesh& mesh);

}  // namespace orthoset
