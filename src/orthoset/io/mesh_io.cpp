#include "orthoset/io/mesh_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>

#include "orthoset/io/file_bytes.hpp"
#include "orthoset/io/obj.hpp"
#include "orthoset/io/ply.hpp"
#include "orthoset/io/stl.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

// `data` is the file or at least its first 4 KB; `size` the file's size.
MeshFormat detect(std::string_view data, std::uint64_t size) {
  if (looks_like_ply(data)) return MeshFormat::kPly;
  const MeshFormat stl = detect_stl(data, size);
  if (stl != MeshFormat::kUnknown) return stl;
  if (looks_like_obj(data)) return MeshFormat::kObj;
  // Not text: a binary STL whose size check failed (its reader says what is wrong).
  if (looks_binary(data)) return MeshFormat::kStlBinary;
  return MeshFormat::kUnknown;
}

MeshFormat from_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl") return MeshFormat::kStlBinary;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".obj") return MeshFormat::kObj;
  return MeshFormat::kUnknown;
}

}  // namespace

MeshFormat detect_format(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError(path, "cannot determine the file size");
  return detect(head, size);
}

Mesh read_mesh_from_memory(const std::string& data, const std::string& name, const ReadOptions& options) {
  switch (detect(data, data.size())) {
    case MeshFormat::kPly:
      return read_ply(data, name);
    case MeshFormat::kStlBinary:
    case MeshFormat::kStlAscii:
      return read_stl(data, name, options);
    case MeshFormat::kObj:
      return read_obj(data, name);
    case MeshFormat::kUnknown:
      break;
  }
  if (data.empty()) throw FormatError(name, "the file is empty");
  throw FormatError(name, "not a mesh file Orthoset reads (STL, PLY or OBJ)");
}

Mesh read_mesh(const std::filesystem::path& path, const ReadOptions& options) {
  return read_mesh_from_memory(read_file_bytes(path), path.string(), options);
}

void write_mesh(const Mesh& mesh, const std::filesystem::path& path, const WriteOptions& options) {
  validate(mesh, path.string());
  MeshFormat f = options.format == MeshFormat::kUnknown ? from_extension(path) : options.format;
  std::string bytes;
  switch (f) {
    case MeshFormat::kStlBinary:
      bytes = write_stl_binary(mesh);
      break;
    case MeshFormat::kPly:
      bytes = write_ply_binary(mesh);
      break;
    case MeshFormat::kObj:
      bytes = write_obj(mesh);
      break;
    case MeshFormat::kStlAscii:
      throw InvalidInput(fmt::format("{}: Orthoset writes binary STL only", path.string()));
    case MeshFormat::kUnknown:
      throw InvalidInput(fmt::format("{}: cannot tell the format from the extension (use .stl, .ply or .obj)",
                                     path.string()));
  }
  write_file_atomically(path, bytes);
}

}  // namespace orthoset
