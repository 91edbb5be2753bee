// libFuzzer target for the tooth-poses reader (`orthoset deform --poses`, `orthoset collide`): poses of
// FDI-numbered teeth with finite vectors, or FormatError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "orthoset/mesh/error.hpp"
#include "orthoset/teeth/poses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    for (const auto& [fdi, m] : orthoset::parse_poses(bytes, "fuzz-poses.json")) {
      if (fdi < 11 || fdi > 85) __builtin_trap();
      if (!m.translation.allFinite() || !m.axis.allFinite() || !std::isfinite(m.angle_deg)) __builtin_trap();
      if (m.pivot && !m.pivot->allFinite()) __builtin_trap();
      if (!m.to_isometry(orthoset::Vec3::Zero()).matrix().allFinite()) __builtin_trap();
    }
  } catch (const orthoset::FormatError&) {
  }
  return 0;
}
