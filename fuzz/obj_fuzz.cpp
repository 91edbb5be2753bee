// libFuzzer target for the OBJ reader: any input either reads into a valid mesh or throws
// FormatError; anything else (another exception, a crash, a sanitizer report, a huge allocation) is a
// finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "orthoset/io/obj.hpp"
#include "orthoset/mesh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const orthoset::Mesh mesh = orthoset::read_obj(bytes, "fuzz.obj");
    orthoset::validate(mesh, "fuzz");  // the reader's contract: what it returns is valid
  } catch (const orthoset::FormatError&) {
  }
  return 0;
}
