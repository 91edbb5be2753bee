// The stage model: the moved teeth and the deformed gum as one surface, ready for printing or milling.
//
// Crown faces + gum faces are the original arch faces and the margins are shared vertices (see
// tooth_extraction.hpp), so the assembled surface is the arch's own connectivity with the moved
// positions of GumMorph::apply: the seam is closed by construction and the tooth caps (tooth_cap.hpp),
// which lie inside the gum, are not part of it. An open scan gets the flat base of base.hpp (its border
// strip trimmed along the base's trim surface, then straight walls and a flat bottom); a closed
// scan (plaster model with its base) is already a solid. check_solid() tells whether the result is
// watertight, manifold and free of self-intersections.
#pragma once

#include <optional>
#include <span>

#include "orthoset/gum/base.hpp"
#include "orthoset/mesh/mesh.hpp"

namespace orthoset {

/// Throws InvalidInput when `moved` does not have one position per arch vertex; add_flat_base's
/// TopologyError when a base is asked for and cannot be built.
Mesh assemble_stage_model(const Mesh& arch, std::span<const Vec3> moved,
                          const std::optional<BasePlane>& base);

}  // namespace orthoset
