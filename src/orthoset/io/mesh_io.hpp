// Reading and writing triangle meshes: STL (binary/ASCII), PLY (ASCII, binary LE/BE), OBJ.
//
// Contract: every reader either returns a valid Mesh (validate() holds, at least one face) or throws
// FormatError naming the file and what is wrong (truncated, counts contradicting the size, NaN or
// infinite coordinates, out-of-range indices, empty mesh), or IoError when the file cannot be opened.
// No reader allocates more than the file's size justifies (a header claiming 2e9 faces in 1 KB fails
// before allocating). The format is detected from content, not from the extension.
// Writers validate the mesh (InvalidInput), write atomically (temporary file in the same folder, then
// rename) and throw IoError. Readers keep degenerate faces (repair drops them). What each format
// accepts in detail: stl.hpp, ply.hpp, obj.hpp and docs/formats.md.
#pragma once

#include <filesystem>
#include <string>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

enum class MeshFormat { kUnknown, kStlBinary, kStlAscii, kPly, kObj };

struct ReadOptions {
  /// STL stores unshared corners: vertices closer than this are welded into one (mm). 0 welds only
  /// exactly equal positions; a negative value keeps every corner separate.
  double weld_tolerance = 0.0;
};

struct WriteOptions {
  /// Output format; kUnknown picks it from the extension (.stl -> binary STL, .ply -> binary PLY, .obj).
  MeshFormat format = MeshFormat::kUnknown;
};

/// Detects the format from the first bytes (and, for STL, the size check of binary STL).
MeshFormat detect_format(const std::filesystem::path& path);

Mesh read_mesh(const std::filesystem::path& path, const ReadOptions& options = {});
/// The same readers over a memory buffer (fuzzers, tests); `name` is used in error messages.
Mesh read_mesh_from_memory(const std::string& data, const std::string& name, const ReadOptions& options = {});

void write_mesh(const Mesh& mesh, const std::filesystem::path& path, const WriteOptions& options = {});

}  // namespace orthoset
