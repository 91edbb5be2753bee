// libFuzzer target for the STL reader: any input either reads into a valid mesh or throws
// FormatError; anything else (another exception, a crash, a sanitizer report, a huge allocation) is a
// finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "orthoset/io/stl.hpp"
#include "orthoset/mesh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // Exact welding, tolerance welding and no welding all go through the same parser.
  for (const double tolerance : {0.0, 1e-3, -1.0}) {
    try {
      const orthoset::Mesh mesh = orthoset::read_stl(bytes, "fuzz.stl", {.weld_tolerance = tolerance});
      orthoset::validate(mesh, "fuzz");  // the reader's contract: what it returns is valid
    } catch (const orthoset::FormatError&) {
    }
  }
  return 0;
}
