// Per-vertex tooth labels in the Teeth3DS JSON form:
//   {"id_patient": "...", "jaw": "upper"|"lower", "labels": [FDI per vertex, 0 = gingiva],
//    "instances": [tooth instance per vertex, 0 = gingiva, teeth 1..n]}
// Extra keys (e.g. "source") are accepted on read and ignored; write_labels writes the four keys above.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

enum class Jaw { kUnknown, kUpper, kLower };

struct ToothLabels {
  std::string id_patient;
  Jaw jaw = Jaw::kUnknown;
  std::vector<int> labels;     ///< FDI number per vertex, 0 = gingiva
  std::vector<int> instances;  ///< 0 = gingiva, 1..n (may be empty when the file has none)
};

/// True for 0 (gingiva) and for permanent (11-18, 21-28, 31-38, 41-48) and primary (51-55 .. 81-85) FDI.
bool is_valid_fdi(int label);

/// Throws FormatError (naming the file) on malformed JSON, missing "labels", non-integer or invalid
/// FDI values, or instances of another length than labels.
ToothLabels read_labels(const std::filesystem::path& path);
ToothLabels read_labels_from_memory(const std::string& data, const std::string& name);
/// Atomic write. Fills "instances" from labels (ascending FDI order) when `labels.instances` is empty.
void write_labels(const ToothLabels& labels, const std::filesystem::path& path);
/// Throws InvalidInput naming both files when the label count differs from the mesh's vertex count.
void check_labels_match(const ToothLabels& labels, const Mesh& mesh, const std::string& labels_name,
                        const std::string& mesh_name);

}  // namespace orthoset
