// Per-vertex scalar fields to colour a mesh by: built-in ones computed from the mesh, or values read
// from a file.
//
// A field spec is one of
//   mean-curvature | curvature   mean curvature (1/mm), geometry/curvature.hpp, fitted over `radius`
//   k-max | k-min | gaussian     principal curvatures (1/mm) and their product (1/mm^2)
//   height                        distance along a given axis from the lowest vertex (mm)
//   ply:NAME                      the vertex property NAME of the mesh's own PLY file (ScalarFieldOptions::
//                                 mesh_path), e.g. ply:quality; any PLY scalar type, ASCII or binary
//   PATH.json                     a JSON array of numbers, or an object whose "values" (or only
//                                 array-valued member) is one; null entries are missing values (NaN)
//   PATH (any other extension)    numbers separated by whitespace, commas or semicolons; '#' comments
// The values must be one per vertex.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

struct ScalarField {
  std::vector<double> values;  ///< one per vertex; NaN = missing
  std::string title;           ///< for the colour bar, with the unit: "mean curvature (1/mm)"
};

struct ScalarFieldOptions {
  double curvature_radius = 1.0;     ///< mm, neighbourhood of the curvature fit
  Vec3 height_axis = Vec3::UnitZ();  ///< unit axis of the built-in "height"
  std::filesystem::path mesh_path;   ///< the PLY that "ply:NAME" reads
};

/// The vertex property `property` of a PLY file, one value per vertex. Throws IoError when the file
/// cannot be read, FormatError (naming the file) when it is no PLY, lacks the property or is truncated.
std::vector<double> read_ply_vertex_property(const std::filesystem::path& path, const std::string& property);

/// True for the names of built-in fields.
bool is_builtin_scalar_field(const std::string& spec);

/// Computes or reads the field `spec` for `mesh`. Throws InvalidInput for an unknown built-in or a
/// value count other than the vertex count, IoError/FormatError (naming the file) for unreadable files.
ScalarField load_scalar_field(const std::string& spec, const Mesh& mesh,
                              const ScalarFieldOptions& options = {});

}  // namespace orthoset
