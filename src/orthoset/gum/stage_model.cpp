#include "orthoset/gum/stage_model.hpp"

#include <fmt/core.h>

#include "orthoset/mesh/error.hpp"

namespace orthoset {

Mesh assemble_stage_model(const Mesh& arch, std::span<const Vec3> moved,
                          const std::optional<BasePlane>& base) {
  if (moved.size() != arch.positions.size()) {
    throw InvalidInput(fmt::format("stage model: {} moved positions for an arch of {} vertices", moved.size(),
                                   arch.positions.size()));
  }
  Mesh stage;
  stage.positions.assign(moved.begin(), moved.end());
  stage.faces = arch.faces;
  stage.colors = arch.colors;
  if (base) return add_flat_base(stage, *base).mesh;
  return stage;
}

}  // namespace orthoset
