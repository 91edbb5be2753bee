// A uniform hash grid over points for fixed-radius neighbour queries (the gum morphs' support radius).
// Internal to the gum module; cell size = query radius, so a query visits 27 cells. Also: spatial thinning
// (SpacedSet), the scan border (border_flags) and the margin points shared by the gum morphs.
#pragma once

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "orthoset/teeth/tooth_extraction.hpp"

namespace orthoset::detail {

/// The cell of p in a uniform grid of cell size `cell` (mm), and its hash key (21 bits per axis).
inline Eigen::Vector3i grid_cell(const Vec3& p, double cell) {
  return {static_cast<int>(std::floor(p.x() / cell)), static_cast<int>(std::floor(p.y() / cell)),
          static_cast<int>(std::floor(p.z() / cell))};
}
inline std::uint64_t grid_key(const Eigen::Vector3i& c) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x()) & 0x1FFFFF) << 42) |
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.y()) & 0x1FFFFF) << 21) |
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.z()) & 0x1FFFFF));
}

class PointGrid {
 public:
  PointGrid(std::vector<Vec3> points, double radius) : points_(std::move(points)), cell_(radius) {
    for (size_t i = 0; i < points_.size(); ++i)
      cells_[key(cell_of(points_[i]))].push_back(static_cast<int>(i));
  }
  const std::vector<Vec3>& points() const noexcept { return points_; }
  /// Calls f(index, distance) for every point within `radius` (the construction radius) of p.
  template <class F>
  void for_each_within(const Vec3& p, F&& f) const {
    visit_within(p, [&](int i, double d2) {
      f(i, std::sqrt(d2));
      return false;
    });
  }
  /// True when some point lies within `radius` of p (stops at the first).
  bool any_within(const Vec3& p) const {
    return visit_within(p, [](int, double) { return true; });
  }
  /// The same for a smaller radius (mm, at most the construction radius).
  bool any_within(const Vec3& p, double radius) const {
    return visit_within(
        p, [](int, double) { return true; }, radius);
  }
  /// Adds a point (queries see it from then on).
  void insert(const Vec3& p) {
    cells_[key(cell_of(p))].push_back(static_cast<int>(points_.size()));
    points_.push_back(p);
  }

 private:
  // Calls stop(index, squared distance) for the points within the radius of p until it returns true;
  // returns whether it did.
  template <class Stop>
  bool visit_within(const Vec3& p, Stop&& stop, double radius = -1.0) const {
    const Eigen::Vector3i c = cell_of(p);
    const double r2 = radius < 0.0 ? cell_ * cell_ : radius * radius;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (int i : it->second) {
            const double d2 = (points_[static_cast<size_t>(i)] - p).squaredNorm();
            if (d2 < r2 && stop(i, d2)) return true;
          }
        }
      }
    }
    return false;
  }

  Eigen::Vector3i cell_of(const Vec3& p) const { return grid_cell(p, cell_); }
  static std::uint64_t key(const Eigen::Vector3i& c) { return grid_key(c); }
  std::vector<Vec3> points_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

/// Points kept at least `spacing` apart (spatial thinning): add() keeps a point only when no kept point
/// lies closer than `spacing` (a per-call spacing no larger than the construction one may be given).
class SpacedSet {
 public:
  explicit SpacedSet(double spacing) : spacing_(spacing), grid_({}, std::max(spacing, 1e-3)) {}
  /// True when some kept point lies closer than `spacing` (<= the construction spacing) to p.
  bool near(const Vec3& p, double spacing) const { return grid_.any_within(p, spacing); }
  bool near(const Vec3& p) const { return near(p, spacing_); }
  void insert(const Vec3& p) { grid_.insert(p); }
  /// Keeps p unless a kept point lies closer than `spacing`; returns whether it was kept.
  bool add(const Vec3& p, double spacing) {
    if (near(p, spacing)) return false;
    insert(p);
    return true;
  }
  bool add(const Vec3& p) { return add(p, spacing_); }

 private:
  double spacing_;
  PointGrid grid_;
};

// Per vertex: 1 on the border of the surface (an edge with one face), 2 when no face uses it, else 0.
// A lean replacement for MeshTopology here (which cost ~2 s of the precompute at 392k vertices): one
// sort of the 3F undirected edges.
inline std::vector<char> border_flags(const Mesh& arch) {
  std::vector<std::uint64_t> edges;
  edges.reserve(arch.faces.size() * 3);
  std::vector<char> flag(arch.positions.size(), 2);
  for (const Face& f : arch.faces) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(f[static_cast<size_t>(k)]);
      const auto b = static_cast<std::uint32_t>(f[static_cast<size_t>((k + 1) % 3)]);
      flag[a] = 0;
      edges.push_back(a < b ? (std::uint64_t{a} << 32 | b) : (std::uint64_t{b} << 32 | a));
    }
  }
  tbb::parallel_sort(edges.begin(), edges.end());  // the largest cost of the precompute's set-up steps
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) {
      flag[static_cast<size_t>(edges[i] >> 32)] = 1;
      flag[static_cast<size_t>(edges[i] & 0xFFFFFFFFu)] = 1;
    }
    i = j;
  }
  return flag;
}

/// `given` when it has one flag per vertex of `arch`, else border_flags(arch) kept in `storage`. Throws
/// InvalidInput for flags of another size.
inline std::span<const char> border_flags_or_computed(const Mesh& arch, std::span<const char> given,
                                                      std::vector<char>& storage) {
  if (given.size() == arch.positions.size()) return given;
  if (!given.empty()) throw InvalidInput("gum: the border flags given do not belong to this arch");
  storage = border_flags(arch);
  return storage;
}

/// The margin vertices of every tooth: rest positions (mm) and the index of their tooth in
/// ArchParts::teeth, in the same order (the points of a PointGrid over the margins).
struct MarginPoints {
  std::vector<Vec3> position;
  std::vector<int> tooth;
};
inline MarginPoints margin_points(const Mesh& arch, const ArchParts& parts) {
  MarginPoints m;
  for (size_t t = 0; t < parts.teeth.size(); ++t) {
    for (int v : parts.teeth[t].margin) {
      m.position.push_back(arch.positions[static_cast<size_t>(v)]);
      m.tooth.push_back(static_cast<int>(t));
    }
  }
  return m;
}

}  // namespace orthoset::detail
