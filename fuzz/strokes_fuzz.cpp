// libFuzzer target for the paint-file reader (`orthoset segment --paint`): strokes or FormatError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "orthoset/mesh/error.hpp"
#include "orthoset/segmentation/segmentation_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    for (const orthoset::PaintStroke& p : orthoset::parse_strokes(bytes, "fuzz-paint.json")) {
      if (!p.center.allFinite() || !(p.radius > 0) || !std::isfinite(p.radius)) __builtin_trap();
    }
  } catch (const orthoset::FormatError&) {
  }
  return 0;
}
