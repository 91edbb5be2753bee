#include "orthoset/segmentation/contact_refinement.hpp"

#include <algorithm>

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

}  // namespace

int settle_contacts_on_planes(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                              std::vector<int>& labels, const ContactOptions& options,
                              std::span<const int> region, std::vector<int>* changed) {
  if (!(options.plane_radius > 0)) return 0;
  const int n = topo.num_vertices();
  thread_local std::vector<char> is_seed, seen, has_normal;  // per thread, all zero between calls
  thread_local std::vector<Vec3> normal;                     // unit normals, valid where has_normal
  if (is_seed.size() != static_cast<size_t>(n)) {
    is_seed.assign(static_cast<size_t>(n), 0);
    seen.assign(static_cast<size_t>(n), 0);
    has_normal.assign(static_cast<size_t>(n), 0);
    normal.assign(static_cast<size_t>(n), Vec3::Zero());
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) is_seed[static_cast<size_t>(s.vertex)] = 1;
  thread_local std::vector<std::pair<int, int>> changes;
  thread_local std::vector<int> near, normals_made;
  changes.clear();
  normals_made.clear();
  // A vertex's unit normal (zero for a vertex without area), each made once per call.
  auto unit_normal = [&](int w) -> const Vec3& {
    if (!has_normal[static_cast<size_t>(w)]) {
      has_normal[static_cast<size_t>(w)] = 1;
      normals_made.push_back(w);
      const Vec3 nw = area_normal(mesh, topo, w);
      normal[static_cast<size_t>(w)] = nw.norm() == 0 ? Vec3::Zero() : Vec3(nw.normalized());
    }
    return normal[static_cast<size_t>(w)];
  };
  const double r2 = options.plane_radius * options.plane_radius;
  auto decide = [&](int v) {
    const int a = labels[static_cast<size_t>(v)];
    if (a <= 0 || is_seed[static_cast<size_t>(v)]) return;
    const int b = other_crown_next_to(topo, labels, v);
    if (b < 0) return;
    // The vertices within plane_radius of v, reached through vertices within it.
    const Vec3& p = mesh.positions[static_cast<size_t>(v)];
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
    for (int w : near) {
      seen[static_cast<size_t>(w)] = 0;
      const int lw = labels[static_cast<size_t>(w)];
      if (w == v || (lw != a && lw != b)) continue;
      // Each side's plane from its vertices off the contested row (none next to the other side's).
      bool contested = false;
      for (int u : topo.vertex_neighbors(w))
        contested = contested || labels[static_cast<size_t>(u)] == a + b - lw;
      if (contested) continue;
      const Vec3& nw = unit_normal(w);
      if (nw.squaredNorm() == 0) continue;
      const Vec3& q = mesh.positions[static_cast<size_t>(w)];
      if (lw == a)
        na += nw, ca += q, ++ka;
      else
        nb += nw, cb += q, ++kb;
    }
    if (ka < 3 || kb < 3 || na.norm() == 0 || nb.norm() == 0) return;
    na.normalize(), nb.normalize(), ca /= ka, cb /= kb;
    if (na.dot(nb) > options.plane_max_cosine) return;
    // In a valley each side's normal leans toward the other side: (na - nb) . (ca - cb) < 0 with the
    // normals pointing out of the solid; the sign turns the heights so that it reads as one either way.
    const double sense = (na - nb).dot(ca - cb) < 0 ? 1.0 : -1.0;
    const double ha = sense * (p - ca).dot(na), hb = sense * (p - cb).dot(nb);
    if (hb < ha) changes.emplace_back(v, b);
  };
  if (region.empty())
    for (int v = 0; v < n; ++v) decide(v);
  else
    for (int v : region) decide(v);
  for (const auto& [v, l] : changes) {
    labels[static_cast<size_t>(v)] = l;
    if (changed) changed->push_back(v);
  }
  for (int w : normals_made) has_normal[static_cast<size_t>(w)] = 0;
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) is_seed[static_cast<size_t>(s.vertex)] = 0;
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
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) is_seed[static_cast<size_t>(s.vertex)] = 1;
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
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) is_seed[static_cast<size_t>(s.vertex)] = 0;
  return static_cast<int>(changes.size());
}

int release_gum_on_normals(const Mesh& mesh, const MeshTopology& topo, std::span<const Seed> seeds,
                           std::vector<int>& labels, const ContactOptions& options, double median_edge,
                           std::span<const int> region, std::vector<int>* changed) {
  if (!(options.gum_radius > 0) || !(options.gum_contact_distance > 0)) return 0;
  const int n = topo.num_vertices();
  thread_local std::vector<char> is_seed, seen, has_normal;  // per thread, all zero between calls
  thread_local std::vector<Vec3> normal;                     // unit normals, valid where has_normal
  if (is_seed.size() != static_cast<size_t>(n)) {
    is_seed.assign(static_cast<size_t>(n), 0);
    seen.assign(static_cast<size_t>(n), 0);
    has_normal.assign(static_cast<size_t>(n), 0);
    normal.assign(static_cast<size_t>(n), Vec3::Zero());
  }
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) is_seed[static_cast<size_t>(s.vertex)] = 1;
  thread_local std::vector<int> near, normals_made, changes;
  changes.clear();
  normals_made.clear();
  auto unit_normal = [&](int w) -> const Vec3& {
    if (!has_normal[static_cast<size_t>(w)]) {
      has_normal[static_cast<size_t>(w)] = 1;
      normals_made.push_back(w);
      const Vec3 nw = area_normal(mesh, topo, w);
      normal[static_cast<size_t>(w)] = nw.norm() == 0 ? Vec3::Zero() : Vec3(nw.normalized());
    }
    return normal[static_cast<size_t>(w)];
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
  auto decide = [&](int v) {
    const int a = labels[static_cast<size_t>(v)];
    if (a <= 0 || is_seed[static_cast<size_t>(v)]) return;
    bool margin = false;
    for (int w : topo.vertex_neighbors(v)) margin = margin || labels[static_cast<size_t>(w)] == 0;
    if (!margin) return;
    const Vec3& u = unit_normal(v);
    if (u.squaredNorm() == 0) return;
    // Each side's mean normal from its vertices off the contested row (none next to the other side's).
    ball(v, radius, [](int) { return false; });
    Vec3 na = Vec3::Zero(), ng = Vec3::Zero();
    int ka = 0, kg = 0;
    for (int w : near) {
      const int lw = labels[static_cast<size_t>(w)];
      if (w == v || (lw != a && lw != 0)) continue;
      const int other = lw == a ? 0 : a;
      bool contested = false;
      for (int x : topo.vertex_neighbors(w)) contested = contested || labels[static_cast<size_t>(x)] == other;
      if (contested) continue;
      const Vec3& nw = unit_normal(w);
      if (nw.squaredNorm() == 0) continue;
      if (lw == a)
        na += nw, ++ka;
      else
        ng += nw, ++kg;
    }
    if (ka < 3 || kg < 3 || na.norm() == 0 || ng.norm() == 0) return;
    if (!(u.dot(ng.normalized()) > u.dot(na.normalized()) + options.gum_margin)) return;
    // Only at a papilla: another crown within gum_contact_distance.
    if (ball(v, options.gum_contact_distance, [&](int w) {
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
  for (int w : normals_made) has_normal[static_cast<size_t>(w)] = 0;
  for (const Seed& s : seeds)
    if (s.vertex >= 0 && s.vertex < n) is_seed[static_cast<size_t>(s.vertex)] = 0;
  return static_cast<int>(changes.size());
}

}  // namespace orthoset
