// Guessing the length unit of a scan from its size (STL carries no unit; Orthoset works in mm).
//
// A dental arch spans about 40-100 mm, a single tooth about 8-12 mm, a model with its base up to
// ~120 mm (../shared/reference/clinical-conventions.md). The largest bounding-box extent L decides:
//   L in [8, 300]  mm              -> millimetres (nothing to do)
//   L in [0.008, 0.3)              -> metres       (x1000)
//   L in [0.3, 8)                  -> inches       (x25.4; centimetres are possible too, the message says so)
//   L in (300, 300000]             -> micrometres  (x0.001)
//   anything else (or an empty mesh) -> unknown
// The guess is advice: callers warn and offer the factor, they never rescale silently.
#pragma once

#include <string>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

enum class LengthUnit { kUnknown, kMillimetres, kMetres, kInches, kMicrometres };

struct UnitGuess {
  LengthUnit unit = LengthUnit::kUnknown;
  double largest_extent = 0.0;  ///< largest bounding-box side, in the file's own unit
  double scale_to_mm = 1.0;     ///< factor that turns the file's unit into mm (1 when mm or unknown)
  /// Whether the size is plausible for a dental scan in mm (unit == kMillimetres).
  bool is_millimetres() const noexcept { return unit == LengthUnit::kMillimetres; }
  /// One sentence for a user: what the size suggests and what to do.
  std::string message;
};

/// Short name: "mm", "m", "in", "um", "unknown".
const char* unit_name(LengthUnit unit);

UnitGuess guess_units(const BoundingBox& box);
UnitGuess guess_units(const Mesh& mesh);

/// Multiplies every position by `factor` (e.g. UnitGuess::scale_to_mm). Throws InvalidInput unless
/// factor is finite and > 0.
void scale_mesh(Mesh& mesh, double factor);

}  // namespace orthoset
