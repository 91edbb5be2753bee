// libFuzzer target for the seeds-file reader (`orthoset segment --seeds`): seeds on the mesh or
// FormatError, nothing else. The mesh is a fixed 4-vertex patch, so "vertex" 0-3 and any "point" resolve.
#include <cstddef>
#include <cstdint>
#include <string>

#include "orthoset/mesh/error.hpp"
#include "orthoset/segmentation/segmentation_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const orthoset::Mesh mesh = [] {
    orthoset::Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5}};
    m.faces = {{0, 1, 2}, {1, 3, 2}};
    return m;
  }();
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    for (const orthoset::ToothSeed& s : orthoset::parse_seeds(bytes, "fuzz-seeds.json", mesh)) {
      if (s.vertex < 0 || s.vertex >= mesh.num_vertices()) __builtin_trap();  // the reader promised a vertex
      if (s.fdi != 0 && !orthoset::is_valid_fdi(s.fdi)) __builtin_trap();     // ... 0 or an FDI number
      if (!(s.free_radius >= 0 || s.free_radius == -1.0)) __builtin_trap();   // ... a length or "none"
      if (!(s.free_cap >= 0 || s.free_cap == -1.0)) __builtin_trap();
    }
  } catch (const orthoset::FormatError&) {
  }
  return 0;
}
