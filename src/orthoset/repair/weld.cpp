#include "orthoset/repair/weld.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "orthoset/io/weld.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {

void select_vertices(Mesh& mesh, const std::vector<int>& old_of_new) {
  auto pick = [&](auto& values) {
    if (values.empty()) return;
    std::remove_reference_t<decltype(values)> out;
    out.reserve(old_of_new.size());
    for (int v : old_of_new) out.push_back(values[static_cast<size_t>(v)]);
    values = std::move(out);
  };
  pick(mesh.positions);
  pick(mesh.colors);
  pick(mesh.normals);
}

int merge_duplicate_vertices(Mesh& mesh, double tolerance) {
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    throw InvalidInput(fmt::format("merge_duplicate_vertices: tolerance must be >= 0 mm, not {}", tolerance));
  }
  const int before = mesh.num_vertices();
  weld_vertices(mesh, tolerance);  // io's hash-grid welder, shared with the STL reader
  return before - mesh.num_vertices();
}

int remove_unreferenced_vertices(Mesh& mesh) {
  const int n = mesh.num_vertices();
  std::vector<char> used(static_cast<size_t>(n), 0);
  for (const Face& f : mesh.faces) {
    for (int v : f) used[static_cast<size_t>(v)] = 1;
  }
  std::vector<int> new_index(static_cast<size_t>(n), -1), old_of_new;
  for (int v = 0; v < n; ++v) {
    if (used[static_cast<size_t>(v)]) {
      new_index[static_cast<size_t>(v)] = static_cast<int>(old_of_new.size());
      old_of_new.push_back(v);
    }
  }
  const int removed = n - static_cast<int>(old_of_new.size());
  if (removed == 0) return 0;
  for (Face& f : mesh.faces) {
    for (int& v : f) v = new_index[static_cast<size_t>(v)];
  }
  select_vertices(mesh, old_of_new);
  return removed;
}

}  // namespace orthoset
