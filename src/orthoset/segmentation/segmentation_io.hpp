// The interactive inputs of a segmentation as files, and its record in a case.
//
// Seeds file:  {"seeds": [{"vertex": 123, "fdi": 11}, {"point": [x, y, z], "fdi": 0}, ...]}
//              ("point" in mm snaps to the nearest vertex; fdi 0 = number automatically; an optional
//              "free_radius" in mm limits that seed's free radius, ToothSeed::free_radius, and an
//              optional "free_cap" in mm caps it for a seed that stays a user's, ToothSeed::free_cap: the
//              automatic mode's record has them, so its seeds given back with --seeds give the same
//              result).
// Paint file:  {"strokes": [{"center": [x, y, z], "radius": 1.5, "mode": "add" | "erase"}, ...]}
// Record:      {"format": "orthoset-segmentation", "version": 1, "jaw": "upper"|"lower"|"unknown",
//               "mode": "automatic"|"seeded", "seeds": [...], "strokes": [...], "teeth": [FDI, ...]}
// Readers throw FormatError naming the file (malformed JSON, a missing list, a value of the wrong type,
// a seed vertex outside the mesh, an "fdi" that is not 0 or an FDI number, a length that is negative or
// not finite, a stroke mode other than "add" / "erase"), IoError when it cannot be opened; nothing else
// (each is fuzzed: fuzz/seeds_fuzz.cpp, strokes_fuzz.cpp, segmentation_record_fuzz.cpp). A record's seed
// vertices are checked to be >= 0 only: the record does not hold its mesh. The parse_* forms read the
// same text from memory, `name` standing for the file. Writers are atomic and throw IoError.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "orthoset/io/labels.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/segmentation/paint.hpp"
#include "orthoset/segmentation/tooth_segmenter.hpp"

namespace orthoset {

std::vector<ToothSeed> read_seeds(const std::filesystem::path& path, const Mesh& mesh);
std::vector<ToothSeed> parse_seeds(const std::string& text, const std::filesystem::path& name,
                                   const Mesh& mesh);
std::vector<PaintStroke> read_strokes(const std::filesystem::path& path);
std::vector<PaintStroke> parse_strokes(const std::string& text, const std::filesystem::path& name);

struct SegmentationRecord {
  Jaw jaw = Jaw::kUnknown;
  std::string mode = "automatic";
  std::vector<ToothSeed> seeds;
  std::vector<PaintStroke> strokes;
  std::vector<int> teeth;  ///< FDI numbers present
};

/// The record as JSON (the form above); seed positions are taken from `mesh` (the seeds' mesh).
nlohmann::json segmentation_record_json(const SegmentationRecord& record, const Mesh& mesh);
/// Parses a record; `path` names its source in the FormatError thrown for a malformed one.
SegmentationRecord segmentation_record_from_json(const nlohmann::json& j, const std::filesystem::path& path);
void write_segmentation_record(const SegmentationRecord& record, const Mesh& mesh,
                               const std::filesystem::path& path);
SegmentationRecord read_segmentation_record(const std::filesystem::path& path);
SegmentationRecord parse_segmentation_record(const std::string& text, const std::filesystem::path& name);

/// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace orthoset
