// Helpers shared by subcommands that offer --json: one JSON document on stdout, nothing else there.
#pragma once

#include <nlohmann/json.hpp>

#include "orthoset/geometry/units.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset::cli {

/// Pretty-prints `doc` to stdout with a final newline.
void print_json(const nlohmann::json& doc);

nlohmann::json to_json(const Vec3& v);
nlohmann::json to_json(const BoundingBox& box);
nlohmann::json to_json(const ManifoldReport& r);
nlohmann::json to_json(const UnitGuess& g);

}  // namespace orthoset::cli
