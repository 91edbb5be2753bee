// libFuzzer target for `orthoset eval-seg`'s label reader (.txt when the first byte is 'T', else JSON) and
// the metrics on what it reads: a label set or FormatError; a set scored against itself is perfect.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "orthoset/mesh/error.hpp"
#include "orthoset/segmentation/segmentation_metrics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool txt = data[0] == 'T';
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const orthoset::LabelSet l = orthoset::parse_label_set(bytes, txt ? "fuzz.txt" : "fuzz.json");
    const std::set<int> distinct(l.labels.begin(), l.labels.end());
    if (distinct.size() > 64 || l.labels.empty()) return 0;  // the matching is O(T^3): keep runs short
    const orthoset::SegmentationScore s = orthoset::score_segmentation(l, l);
    if (!l.tooth_type && (s.acc != 1.0 || s.missed != 0 || s.extra != 0)) __builtin_trap();
  } catch (const orthoset::FormatError&) {
  }
  return 0;
}
