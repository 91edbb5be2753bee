#include "orthoset/segmentation/contact_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace orthoset {
namespace {

// Area-weighted normal of v (unnormalised: the sum of its faces' cross products).
Vec3 area_normal(const Mesh& mesh, const MeshTopology& topo, int v) {
  Vec3 n = Vec3::Zero();
  for (int f : topo.vertex_faces(v)) {
    const auto& fv = mesh.faces[static_cast<size_t>(f)];
    const Vec3& a = mesh.positions[static_cast<size_t>(fv[0])];
    n += (mesh.positions[static_cast<size_t>(fv[1])] - a)
             .cross(mesh.positions[static_cast<size_t>(fv[2])] - a);
  }
  return n;
}

// The lowest-numbered crown other than v's own among v's neighbours (the crown v is in contact with), or
// -1 where v touches no other crown.
int other_crown_next_to(const MeshTopology& topo, const std::vector<int>& labels, int v) {
  const int a = labels[static_cast<size_t>(v)];
  int b = -1;
  for (int w : topo.vertex_neighbors(v)) {
    const int lw = labels[static_cast<size_t>(w)];
    if (lw > 0 && lw != a) b = b < 0 ? lw : std::min(b, lw);
  }
  return b;
}

// A rule's per-vertex scratch arrays, kept per thread between calls (all zero between calls).
struct BallScratch {
  std::vector<char> is_seed, seen, has_normal;
  std::vector<Vec3> normal;       // unit normals, valid where has_normal
  std::vector<int> normals_made;  // where has_normal is set (this call)
  void fit(int n) {
    if (is_seed.size() == static_cast<size_t>(n)) return;
    is_seed.assign(static_cast<size_t>(n), 0);
    seen.assign(static_cast<size_t>(n), 0);
    has_normal.assign(static_cast<size_t>(n), 0);
    normal.assign(static_cast<size_t>(n), Vec3::Zero());
  }
  // Makes w's unit normal (zero for a vertex without area) unless it was made in this call; true when it
  // is made now.
  bool make_normal(const Mesh& mesh, const MeshTopology& topo, int w) {
    if (has_normal[static_cast<size_t>(w)]) return false;
    has_normal[static_cast<size_t>(w)] = 1;
    normals_made.push_back(w);
    const Vec3 nw = area_normal(mesh, topo, w);
    normal[static_cast<size_t>(w)] = nw.norm() == 0 ? Vec3::Zero() : Vec3(nw.normalized());
    return true;
  }
  // Forgets the normals made in this call (has_normal all zero again).
  void forget_normals() {
    for (int w : normals_made) has_normal[static_cast<size_t>(w)] = 0;
    normals_made.clear();
  }
};

// Sets is_seed to `value` at the seeds' vertices (those on the mesh).
void mark_seeds(std::vector<char>& is_seed, std::span<const Seed> seeds, char value) {
  const int n = static_cast<int>(is_seed.size());
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) is_seed[static_cast<size_t>(s.vertex)] = value;
}

}  // namespace

int settle_contacts_on_planes(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                              std::vector<int>& labels, const ContactOptions& options,
                              std::span<const int> region, std::vector<int>* changed, double median_edge) {
  if (!(options.plane_radius > 0)) return 0;
  const int n = topo.num_vertices();
  thread_local BallScratch scratch;  // per thread, one per rule
  scratch.fit(n);
  mark_seeds(scratch.is_seed, seeds, 1);
  std::vector<char>& is_seed = scratch.is_seed;
  std::vector<char>& seen = scratch.seen;
  std::vector<Vec3>& normal = scratch.normal;
  thread_local std::vector<std::pair<int, int>> changes;
  thread_local std::vector<int> near, side;
  changes.clear();
  // A vertex's unit normal (zero for a vertex without area), each made once per call.
  auto unit_normal = [&](int w) -> const Vec3& {
    scratch.make_normal(mesh, topo, w);
    return normal[static_cast<size_t>(w)];
  };
  // Each side's plane through the vertices within `radius` of v (v left out, each side off the contested
  // row: none next to the other side's), and the decision it gives: 1 = v goes to b, 0 = v stays, -1 = no
  // decision (too few vertices, the two faces do not face each other, or a side lies farther than
  // `flatness` (RMS, mm; < 0 = no limit) off its plane).
  auto vote = [&](int v, int a, int b, double radius, double flatness) {
    const Vec3& p = mesh.positions[static_cast<size_t>(v)];
    const double r2 = radius * radius;
    near.assign(1, v);
    seen[static_cast<size_t>(v)] = 1;
    for (size_t k = 0; k < near.size(); ++k)
      for (int w : topo.vertex_neighbors(near[k]))
        if (!seen[static_cast<size_t>(w)] &&
            (mesh.positions[static_cast<size_t>(w)] - p).squaredNorm() < r2) {
          seen[static_cast<size_t>(w)] = 1;
          near.push_back(w);
        }
    Vec3 na = Vec3::Zero(), nb = Vec3::Zero(), ca = Vec3::Zero(), cb = Vec3::Zero();
    int ka = 0, kb = 0;
    side.clear();
    for (int w : near) {
      seen[static_cast<size_t>(w)] = 0;
      const int lw = labels[static_cast<size_t>(w)];
      if (w == v || (lw != a && lw != b)) continue;
      bool contested = false;
      for (int u : topo.vertex_neighbors(w))
        contested = contested || labels[static_cast<size_t>(u)] == a + b - lw;
      if (contested) continue;
      const Vec3& nw = unit_normal(w);
      if (nw.squaredNorm() == 0) continue;
      const Vec3& q = mesh.positions[static_cast<size_t>(w)];
      side.push_back(w);
      if (lw == a)
        na += nw, ca += q, ++ka;
      else
        nb += nw, cb += q, ++kb;
    }
    if (ka < 3 || kb < 3 || na.norm() == 0 || nb.norm() == 0) return -1;
    na.normalize(), nb.normalize(), ca /= ka, cb /= kb;
    if (na.dot(nb) > options.plane_max_cosine) return -1;
    if (flatness >= 0) {
      double sa = 0, sb = 0;
      for (int w : side) {
        const Vec3& q = mesh.positions[static_cast<size_t>(w)];
        if (labels[static_cast<size_t>(w)] == a)
          sa += std::pow((q - ca).dot(na), 2);
        else
          sb += std::pow((q - cb).dot(nb), 2);
      }
      if (sa > flatness * flatness * ka || sb > flatness * flatness * kb) return -1;
    }
    // In a valley each side's normal leans toward the other side: (na - nb) . (ca - cb) < 0 with the
    // normals pointing out of the solid; the sign turns the heights so that it reads as one either way.
    const double sense = (na - nb).dot(ca - cb) < 0 ? 1.0 : -1.0;
    const double ha = sense * (p - ca).dot(na), hb = sense * (p - cb).dot(nb);
    return hb < ha ? 1 : 0;
  };
  const double wide_radius = options.plane_wide_rings * median_edge;
  const bool wide = wide_radius > options.plane_radius && options.plane_wide_flatness >= 0;
  auto decide = [&](int v) {
    const int a = labels[static_cast<size_t>(v)];
    if (a <= 0 || is_seed[static_cast<size_t>(v)]) return;
    const int b = other_crown_next_to(topo, labels, v);
    if (b < 0) return;
    int d = wide ? vote(v, a, b, wide_radius, options.plane_wide_flatness * median_edge) : -1;
    if (d < 0) d = vote(v, a, b, options.plane_radius, -1.0);
    if (d == 1) changes.emplace_back(v, b);
  };
  if (region.empty())
    for (int v = 0; v < n; ++v) decide(v);
  else
    for (int v : region) decide(v);
  for (const auto& [v, l] : changes) {
    labels[static_cast<size_t>(v)] = l;
    if (changed) changed->push_back(v);
  }
  scratch.forget_normals();
  mark_seeds(is_seed, seeds, 0);
  return static_cast<int>(changes.size());
}

int refine_contacts(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                    std::vector<int>& labels, const ContactOptions& options, std::span<const int> region) {
  if (options.margin < 0 || options.rings <= 0) return 0;
  const int n = topo.num_vertices();
  thread_local std::vector<char> is_seed, seen;  // per thread, all zero between calls
  if (is_seed.size() != static_cast<size_t>(n)) {
    is_seed.assign(static_cast<size_t>(n), 0);
    seen.assign(static_cast<size_t>(n), 0);
  }
  mark_seeds(is_seed, seeds, 1);
  thread_local std::vector<std::pair<int, int>> changes;
  thread_local std::vector<int> near, ring, next;
  changes.clear();
  auto decide = [&](int v) {
    const int a = labels[static_cast<size_t>(v)];
    if (a <= 0 || is_seed[static_cast<size_t>(v)]) return;
    const int b = other_crown_next_to(topo, labels, v);
    if (b < 0) return;
    // The vertices within `rings` rings of v.
    near.assign(1, v);
    ring.assign(1, v);
    seen[static_cast<size_t>(v)] = 1;
    for (int r = 0; r < options.rings; ++r) {
      next.clear();
      for (int x : ring)
        for (int w : topo.vertex_neighbors(x))
          if (!seen[static_cast<size_t>(w)]) {
            seen[static_cast<size_t>(w)] = 1;
            next.push_back(w);
            near.push_back(w);
          }
      ring.swap(next);
    }
    Vec3 na = Vec3::Zero(), nb = Vec3::Zero();
    for (int w : near) {
      seen[static_cast<size_t>(w)] = 0;
      if (w == v) continue;
      const int lw = labels[static_cast<size_t>(w)];
      if (lw == a) na += area_normal(mesh, topo, w).normalized();
      if (lw == b) nb += area_normal(mesh, topo, w).normalized();
    }
    const Vec3 nv = area_normal(mesh, topo, v);
    if (na.norm() == 0 || nb.norm() == 0 || nv.norm() == 0) return;
    const Vec3 u = nv.normalized();
    if (u.dot(nb.normalized()) > u.dot(na.normalized()) + options.margin) changes.emplace_back(v, b);
  };
  if (region.empty())
    for (int v = 0; v < n; ++v) decide(v);
  else
    for (int v : region) decide(v);
  for (const auto& [v, l] : changes) labels[static_cast<size_t>(v)] = l;
  mark_seeds(is_seed, seeds, 0);
  return static_cast<int>(changes.size());
}

int release_gum_on_normals(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                           std::vector<int>& labels, const ContactOptions& options, double median_edge,
                           std::span<const int> region, std::vector<int>* changed) {
  if (!(options.gum_radius > 0) || !(options.gum_contact_distance > 0)) return 0;
  const int n = topo.num_vertices();
  thread_local BallScratch scratch;  // per thread, one per rule
  scratch.fit(n);
  mark_seeds(scratch.is_seed, seeds, 1);
  std::vector<char>& is_seed = scratch.is_seed;
  std::vector<char>& seen = scratch.seen;
  std::vector<Vec3>& normal = scratch.normal;
  // Per vertex, made once per call with its normal: the lowest and highest crown label among its
  // neighbours (0 = none) and whether one of them is gingiva, so that each side's contested row is read
  // without walking the neighbours again for every ball it falls in.
  struct Touch {
    int low = 0, high = 0;
    bool gum = false;
  };
  thread_local std::vector<Touch> touch;
  if (touch.size() != static_cast<size_t>(n)) touch.assign(static_cast<size_t>(n), Touch{});
  thread_local std::vector<int> near, changes;
  changes.clear();
  auto unit_normal = [&](int w) -> const Vec3& {
    if (scratch.make_normal(mesh, topo, w)) {
      Touch t;
      for (int x : topo.vertex_neighbors(w)) {
        const int lx = labels[static_cast<size_t>(x)];
        if (lx == 0) t.gum = true;
        if (lx > 0) t.low = t.low == 0 ? lx : std::min(t.low, lx), t.high = std::max(t.high, lx);
      }
      touch[static_cast<size_t>(w)] = t;
    }
    return normal[static_cast<size_t>(w)];
  };
  // Whether w (labelled a or 0) has a neighbour of the other side (0 or a); unit_normal(w) made first.
  auto contested = [&](int w, int a) {
    const Touch& t = touch[static_cast<size_t>(w)];
    if (labels[static_cast<size_t>(w)] == a) return t.gum;
    if (a < t.low || a > t.high) return false;
    if (t.low == t.high) return true;
    for (int x : topo.vertex_neighbors(w))
      if (labels[static_cast<size_t>(x)] == a) return true;
    return false;
  };
  // The vertices within `radius` of v, reached through vertices within it, into `near` (v first); stops
  // early once `stop` holds for one of them. `seen` is left all zero.
  auto ball = [&](int v, double radius, auto&& stop) {
    const Vec3& p = mesh.positions[static_cast<size_t>(v)];
    const double r2 = radius * radius;
    near.assign(1, v);
    seen[static_cast<size_t>(v)] = 1;
    bool stopped = false;
    for (size_t k = 0; k < near.size() && !stopped; ++k)
      for (int w : topo.vertex_neighbors(near[k]))
        if (!seen[static_cast<size_t>(w)] &&
            (mesh.positions[static_cast<size_t>(w)] - p).squaredNorm() < r2) {
          seen[static_cast<size_t>(w)] = 1;
          near.push_back(w);
          if (stop(w)) {
            stopped = true;
            break;
          }
        }
    for (int w : near) seen[static_cast<size_t>(w)] = 0;
    return stopped;
  };
  const double radius = std::max(options.gum_radius, options.gum_rings * median_edge);
  // In a full pass (no `region`), the crowns' boundary vertices (next to another label) on a grid of
  // gum_contact_distance cells: a vertex with no other crown's boundary vertex within that distance has no
  // papilla beside it and is passed over before its normals are fitted (the same decisions, cheaper).
  const double d = options.gum_contact_distance;
  thread_local std::unordered_map<std::uint64_t, std::vector<int>> grid;
  grid.clear();
  auto cell_of = [&](const Vec3& q, int dx, int dy, int dz) {
    auto c = [&](double x, int o) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / d)) + o + (1 << 20)) &
             0x1fffff;
    };
    return c(q.x(), dx) | c(q.y(), dy) << 21 | c(q.z(), dz) << 42;
  };
  if (region.empty())
    for (int w = 0; w < n; ++w) {
      const int lw = labels[static_cast<size_t>(w)];
      if (lw <= 0) continue;
      bool boundary = false;
      for (int x : topo.vertex_neighbors(w)) boundary = boundary || labels[static_cast<size_t>(x)] != lw;
      if (boundary) grid[cell_of(mesh.positions[static_cast<size_t>(w)], 0, 0, 0)].push_back(w);
    }
  auto other_crown_near = [&](int v, int a) {
    const Vec3& p = mesh.positions[static_cast<size_t>(v)];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(cell_of(p, dx, dy, dz));
          if (it == grid.end()) continue;
          for (int w : it->second) {
            const int lw = labels[static_cast<size_t>(w)];
            if (lw != a && (mesh.positions[static_cast<size_t>(w)] - p).squaredNorm() < d * d) return true;
          }
        }
    return false;
  };
  auto decide = [&](int v) {
    const int a = labels[static_cast<size_t>(v)];
    if (a <= 0 || is_seed[static_cast<size_t>(v)]) return;
    bool margin = false;
    for (int w : topo.vertex_neighbors(v)) margin = margin || labels[static_cast<size_t>(w)] == 0;
    if (!margin || (region.empty() && !other_crown_near(v, a))) return;
    const Vec3& u = unit_normal(v);
    if (u.squaredNorm() == 0) return;
    // Each side's mean normal from its vertices off the contested row (none next to the other side's).
    ball(v, radius, [](int) { return false; });
    Vec3 na = Vec3::Zero(), ng = Vec3::Zero();
    int ka = 0, kg = 0;
    bool other_crown = false;  // in the ball: then within gum_contact_distance too, when that is wider
    for (int w : near) {
      const int lw = labels[static_cast<size_t>(w)];
      other_crown = other_crown || (lw > 0 && lw != a);
      if (w == v || (lw != a && lw != 0)) continue;
      const Vec3& nw = unit_normal(w);
      if (contested(w, a) || nw.squaredNorm() == 0) continue;
      if (lw == a)
        na += nw, ++ka;
      else
        ng += nw, ++kg;
    }
    if (ka < 3 || kg < 3 || na.norm() == 0 || ng.norm() == 0) return;
    if (!(u.dot(ng.normalized()) > u.dot(na.normalized()) + options.gum_margin)) return;
    // Only at a papilla: another crown within gum_contact_distance.
    if ((other_crown && radius <= options.gum_contact_distance) ||
        ball(v, options.gum_contact_distance, [&](int w) {
          const int lw = labels[static_cast<size_t>(w)];
          return lw > 0 && lw != a;
        }))
      changes.push_back(v);
  };
  if (region.empty())
    for (int v = 0; v < n; ++v) decide(v);
  else
    for (int v : region) decide(v);
  for (int v : changes) {
    labels[static_cast<size_t>(v)] = 0;
    if (changed) changed->push_back(v);
  }
  scratch.forget_normals();
  mark_seeds(is_seed, seeds, 0);
  return static_cast<int>(changes.size());
}

}  // namespace orthoset
