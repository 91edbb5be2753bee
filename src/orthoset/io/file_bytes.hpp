// Whole-file reads and atomic whole-file writes, shared by every reader and writer.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace orthoset {

/// The file's bytes. Throws IoError naming the file when it cannot be opened or read (a folder, a
/// missing file, a read error).
std::string read_file_bytes(const std::filesystem::path& path);

/// Writes `content` to a temporary file in the same folder, flushes it and renames it over `path`,
/// so `path` either keeps its old content or gets the complete new one. Throws IoError naming `path`;
/// the temporary file is removed on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace orthoset
