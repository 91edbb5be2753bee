// libFuzzer target for the case's segmentation record reader: a record or FormatError; a record read
// back from its own JSON (on a mesh holding its seed vertices) is the same record.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "orthoset/mesh/error.hpp"
#include "orthoset/segmentation/segmentation_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const orthoset::SegmentationRecord r = orthoset::parse_segmentation_record(bytes, "fuzz-record.json");
    int top = -1;
    for (const orthoset::ToothSeed& s : r.seeds) {
      if (s.vertex < 0 || (s.fdi != 0 && !orthoset::is_valid_fdi(s.fdi))) __builtin_trap();
      top = std::max(top, s.vertex);
    }
    for (const int fdi : r.teeth)
      if (fdi == 0 || !orthoset::is_valid_fdi(fdi)) __builtin_trap();
    if (top < 4096) {  // a mesh large enough for the seeds' positions, kept small
      orthoset::Mesh mesh;
      mesh.positions.assign(static_cast<size_t>(top + 1), orthoset::Vec3(1, 2, 3));
      const orthoset::SegmentationRecord back = orthoset::parse_segmentation_record(
          orthoset::segmentation_record_json(r, mesh).dump(), "fuzz-record-back.json");
      if (back.seeds != r.seeds || back.teeth != r.teeth || back.strokes.size() != r.strokes.size() ||
          back.jaw != r.jaw || back.mode != r.mode)
        __builtin_trap();
    }
  } catch (const orthoset::FormatError&) {
  }
  return 0;
}
