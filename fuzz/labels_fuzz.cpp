// libFuzzer target for the Teeth3DS label reader: valid labels or FormatError, nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const orthoset::ToothLabels l = orthoset::read_labels_from_memory(bytes, "fuzz.json");
    for (const int v : l.labels) {
      if (!orthoset::is_valid_fdi(v)) __builtin_trap();  // the reader promised valid FDI numbers
    }
  } catch (const orthoset::FormatError&) {
  }
  return 0;
}
