#include "orthoset/io/weld.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

std::uint64_t mix(std::uint64_t h) {
  // splitmix64 finaliser: a cheap, well-spread 64-bit hash.
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v + 0.0);
}  // -0 -> +0

size_t table_size_for(size_t n) {
  size_t cap = 16;
  while (cap < 2 * n) cap <<= 1;
  return cap;
}

WeldResult weld_exact(const std::vector<Vec3>& points) {
  WeldResult out;
  out.remap.assign(points.size(), -1);
  out.positions.reserve(points.size() / 4 + 16);
  const size_t cap = table_size_for(points.size());
  const size_t mask = cap - 1;
  std::vector<int> slots(cap, -1);  // index into out.positions
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const std::uint64_t bx = bits(p.x()), by = bits(p.y()), bz = bits(p.z());
    size_t s = static_cast<size_t>(mix(bx ^ mix(by ^ mix(bz)))) & mask;
    for (;;) {
      const int v = slots[s];
      if (v < 0) {
        slots[s] = static_cast<int>(out.positions.size());
        out.remap[i] = slots[s];
        out.positions.push_back(p);
        break;
      }
      const Vec3& q = out.positions[static_cast<size_t>(v)];
      if (bits(q.x()) == bx && bits(q.y()) == by && bits(q.z()) == bz) {
        out.remap[i] = v;
        break;
      }
      s = (s + 1) & mask;
    }
  }
  return out;
}

struct CellTable {
  // Open addressing from grid cell to the first kept vertex of that cell; `next` chains the rest.
  std::vector<std::int64_t> keys;
  std::vector<int> heads;
  size_t mask = 0;

  explicit CellTable(size_t n) {
    const size_t cap = table_size_for(n);
    keys.assign(cap, 0);
    heads.assign(cap, -1);
    mask = cap - 1;
  }
  static std::int64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    // 21 bits per axis: ample for a scan (2^21 cells of the tolerance per axis).
    const std::int64_t m = (1 << 21) - 1;
    return ((x & m) << 42) | ((y & m) << 21) | (z & m);
  }
  int* find(std::int64_t k, bool insert) {
    size_t s = static_cast<size_t>(mix(static_cast<std::uint64_t>(k))) & mask;
    for (;;) {
      if (heads[s] < 0) {
        if (!insert) return nullptr;
        keys[s] = k;
        return &heads[s];
      }
      if (keys[s] == k) return &heads[s];
      s = (s + 1) & mask;
    }
  }
};

std::int64_t cell(double coordinate, double inv_size) {
  // Clamped so that absurd coordinate/tolerance ratios cannot overflow the integer conversion.
  const double c = std::clamp(std::floor(coordinate * inv_size), -4.0e15, 4.0e15);
  return static_cast<std::int64_t>(c);
}

WeldResult weld_tolerant(const std::vector<Vec3>& points, double tolerance) {
  WeldResult out;
  out.remap.assign(points.size(), -1);
  out.positions.reserve(points.size() / 4 + 16);
  std::vector<int> next;  // per kept vertex: next kept vertex in the same cell
  next.reserve(points.size() / 4 + 16);
  CellTable table(points.size());
  // Cells of 8 tolerances: a point's tolerance box [p - tol, p + tol] crosses a cell border on an axis
  // with probability 1/4, so about 2 cells are probed per point instead of 27.
  const double size = 8.0 * tolerance;
  const double inv = 1.0 / size;
  const double tol2 = tolerance * tolerance;
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    std::int64_t lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = cell(p[k] - tolerance, inv);
      hi[k] = cell(p[k] + tolerance, inv);
    }
    int found = -1;
    for (std::int64_t x = lo[0]; x <= hi[0] && found < 0; ++x) {
      for (std::int64_t y = lo[1]; y <= hi[1] && found < 0; ++y) {
        for (std::int64_t z = lo[2]; z <= hi[2] && found < 0; ++z) {
          const int* head = table.find(CellTable::key(x, y, z), false);
          for (int v = head ? *head : -1; v >= 0; v = next[static_cast<size_t>(v)]) {
            if ((out.positions[static_cast<size_t>(v)] - p).squaredNorm() <= tol2) {
              found = v;
              break;
            }
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<int>(out.positions.size());
      out.positions.push_back(p);
      int* head = table.find(CellTable::key(cell(p.x(), inv), cell(p.y(), inv), cell(p.z(), inv)), true);
      next.push_back(*head);
      *head = found;
    }
    out.remap[i] = found;
  }
  return out;
}

}  // namespace

WeldResult weld_points(const std::vector<Vec3>& points, double tolerance) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) {
    throw InvalidInput("weld_points: the tolerance must be a finite number >= 0 mm");
  }
  return tolerance == 0.0 ? weld_exact(points) : weld_tolerant(points, tolerance);
}

void weld_vertices(Mesh& mesh, double tolerance) {
  WeldResult w = weld_points(mesh.positions, tolerance);
  const size_t n = w.positions.size();
  auto compact = [&](auto& attribute) {
    if (attribute.empty()) return;
    std::remove_reference_t<decltype(attribute)> kept(n);
    std::vector<bool> done(n, false);
    for (size_t i = 0; i < w.remap.size(); ++i) {
      const auto v = static_cast<size_t>(w.remap[i]);
      if (!done[v]) {
        kept[v] = attribute[i];
        done[v] = true;
      }
    }
    attribute = std::move(kept);
  };
  compact(mesh.colors);
  compact(mesh.normals);
  for (Face& f : mesh.faces) {
    for (int& v : f) v = w.remap[static_cast<size_t>(v)];
  }
  mesh.positions = std::move(w.positions);
}

}  // namespace orthoset
