#include "orthoset/repair/weld.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<size_t>(x)] != x) {
    parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    x = parent[static_cast<size_t>(x)];
  }
  return x;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b) std::swap(a, b);
  parent[static_cast<size_t>(a)] = b;  // the smaller index is the root
}

// Applies a vertex -> representative map (representative <= vertex) and compacts.
int apply_representatives(Mesh& mesh, std::vector<int>& parent) {
  const int n = mesh.num_vertices();
  std::vector<int> new_index(static_cast<size_t>(n), -1);
  std::vector<int> old_of_new;
  old_of_new.reserve(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) {
    const int r = find_root(parent, v);
    if (r == v) {
      new_index[static_cast<size_t>(v)] = static_cast<int>(old_of_new.size());
      old_of_new.push_back(v);
    }
  }
  for (int v = 0; v < n; ++v)
    new_index[static_cast<size_t>(v)] = new_index[static_cast<size_t>(find_root(parent, v))];
  for (Face& f : mesh.faces) {
    for (int& v : f) v = new_index[static_cast<size_t>(v)];
  }
  const int removed = n - static_cast<int>(old_of_new.size());
  if (removed > 0) select_vertices(mesh, old_of_new);
  return removed;
}

}  // namespace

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
  const int n = mesh.num_vertices();
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  if (tolerance == 0.0) {
    std::vector<int> order(parent);
    const auto& p = mesh.positions;
    auto less = [&](int a, int b) {
      const Vec3 &x = p[static_cast<size_t>(a)], &y = p[static_cast<size_t>(b)];
      if (x.x() != y.x()) return x.x() < y.x();
      if (x.y() != y.y()) return x.y() < y.y();
      if (x.z() != y.z()) return x.z() < y.z();
      return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    for (size_t i = 1; i < order.size(); ++i) {
      if (p[static_cast<size_t>(order[i])] == p[static_cast<size_t>(order[i - 1])])
        unite(parent, order[i], order[i - 1]);
    }
    return apply_representatives(mesh, parent);
  }
  // Uniform grid of cell size = tolerance: close pairs lie in the same or an adjacent cell.
  struct KeyHash {
    size_t operator()(const std::array<long long, 3>& k) const noexcept {
      return static_cast<size_t>(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
    }
  };
  std::unordered_map<std::array<long long, 3>, std::vector<int>, KeyHash> grid;
  grid.reserve(static_cast<size_t>(n));
  auto cell = [&](const Vec3& x) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(x.x() / tolerance)),
                                    static_cast<long long>(std::floor(x.y() / tolerance)),
                                    static_cast<long long>(std::floor(x.z() / tolerance))};
  };
  for (int v = 0; v < n; ++v) grid[cell(mesh.positions[static_cast<size_t>(v)])].push_back(v);
  const double tol2 = tolerance * tolerance;
  for (int v = 0; v < n; ++v) {
    const Vec3& x = mesh.positions[static_cast<size_t>(v)];
    const auto c = cell(x);
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int u : it->second) {
            if (u < v && (mesh.positions[static_cast<size_t>(u)] - x).squaredNorm() <= tol2)
              unite(parent, u, v);
          }
        }
      }
    }
  }
  return apply_representatives(mesh, parent);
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
