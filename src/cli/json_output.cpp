#include "json_output.hpp"

#include <fmt/core.h>

namespace orthoset::cli {

void print_json(const nlohmann::json& doc) {
  fmt::print("{}\n", doc.dump(2));
}

nlohmann::json to_json(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

nlohmann::json to_json(const BoundingBox& box) {
  if (box.empty()) return nullptr;
  return {{"min", to_json(box.min)}, {"max", to_json(box.max)}, {"extent", to_json(box.extent())}};
}

nlohmann::json to_json(const ManifoldReport& r) {
  return {{"components", r.components},
          {"boundary_loops", r.boundary_loops},
          {"boundary_edges", r.boundary_edges},
          {"non_manifold_edges", r.non_manifold_edges},
          {"non_manifold_vertices", r.non_manifold_vertices},
          {"inconsistent_edges", r.inconsistent_edges},
          {"isolated_vertices", r.isolated_vertices},
          {"degenerate_faces", r.degenerate_faces},
          {"manifold", r.is_manifold()},
          {"oriented", r.is_oriented()},
          {"closed", r.is_closed()},
          {"watertight", r.is_watertight()}};
}

nlohmann::json to_json(const UnitGuess& g) {
  return {{"unit", unit_name(g.unit)},
          {"largest_extent", g.largest_extent},
          {"scale_to_mm", g.scale_to_mm},
          {"millimetres", g.is_millimetres()},
          {"message", g.message}};
}

}  // namespace orthoset::cli
