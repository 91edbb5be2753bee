// libFuzzer target for read_mesh_from_memory: format detection from content, then the chosen reader.
// Its corpus is the STL, PLY and OBJ corpora together (scripts/run-fuzzers.sh).
#include <cstddef>
#include <cstdint>
#include <string>

#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const orthoset::Mesh mesh = orthoset::read_mesh_from_memory(bytes, "fuzz.mesh");
    orthoset::validate(mesh, "fuzz");
  } catch (const orthoset::FormatError&) {
  }
  return 0;
}
