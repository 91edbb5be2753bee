#include "orthoset/geometry/units.hpp"

#include <fmt/format.h>

#include <cmath>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"

namespace orthoset {

const char* unit_name(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetres:
      return "mm";
    case LengthUnit::kMetres:
      return "m";
    case LengthUnit::kInches:
      return "in";
    case LengthUnit::kMicrometres:
      return "um";
    case LengthUnit::kUnknown:
      break;
  }
  return "unknown";
}

UnitGuess guess_units(const BoundingBox& box) {
  UnitGuess g;
  if (box.empty()) {
    g.message = "The mesh is empty, so its unit cannot be guessed.";
    return g;
  }
  const double l = box.extent().maxCoeff();
  g.largest_extent = l;
  if (l >= 8.0 && l <= 300.0) {
    g.unit = LengthUnit::kMillimetres;
    g.message = fmt::format("The largest extent is {:.4g}, plausible for a dental scan in millimetres.", l);
  } else if (l >= 0.008 && l < 0.3) {
    g.unit = LengthUnit::kMetres;
    g.scale_to_mm = 1000.0;
    g.message = fmt::format(
        "The largest extent is {:.4g}: this scan was probably saved in metres; scale by 1000 to get "
        "millimetres ({:.4g} mm).",
        l, l * 1000.0);
  } else if (l >= 0.3 && l < 8.0) {
    g.unit = LengthUnit::kInches;
    g.scale_to_mm = 25.4;
    g.message = fmt::format(
        "The largest extent is {:.4g}: this scan was probably saved in inches (or centimetres); scale by "
        "25.4 to get millimetres ({:.4g} mm), or by 10 for centimetres.",
        l, l * 25.4);
  } else if (l > 300.0 && l <= 300000.0) {
    g.unit = LengthUnit::kMicrometres;
    g.scale_to_mm = 0.001;
    g.message = fmt::format(
        "The largest extent is {:.4g}: this scan was probably saved in micrometres; scale by 0.001 to get "
        "millimetres ({:.4g} mm).",
        l, l * 0.001);
  } else {
    g.message =
        fmt::format("The largest extent is {:.4g}, implausible for a dental scan in any common unit.", l);
  }
  return g;
}

UnitGuess guess_units(const Mesh& mesh) {
  return guess_units(bounding_box(mesh));
}

void scale_mesh(Mesh& mesh, double factor) {
  if (!std::isfinite(factor) || factor <= 0.0) {
    throw InvalidInput(fmt::format("scale_mesh: the factor must be finite and positive, not {}", factor));
  }
  for (Vec3& p : mesh.positions) p *= factor;
}

}  // namespace orthoset
