#include "orthoset/gum/base.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/teeth/planar_triangulation.hpp"

namespace orthoset {
namespace {

struct PlaneFrame {
  Vec3 up, e1, e2;
  explicit PlaneFrame(const Vec3& u) : up(u.normalized()), e1(up.unitOrthogonal()), e2(up.cross(e1)) {}
  Vec3 local(const Vec3& p) const { return {p.dot(e1), p.dot(e2), p.dot(up)}; }
};

// The paraboloids fall by `kDrop` mm at the edge of their support; beyond it an apex is ignored.
constexpr double kDrop = 15.0;  // mm
// Height above the trim surface of a vertex beyond every apex's support (the surface is -infinity there).
constexpr double kFar = 1e3;  // mm
// Height above the trim surface given to a protected vertex below it that the cut would pinch (others
// are put on the cut).
constexpr double kProtected = 1e-9;  // mm
// A vertex is moved onto the cut when the cut crosses one of its edges within kSnap of the edge's
// length and within kMaxSnap from it.
constexpr double kSnap = 0.2;
constexpr double kMaxSnap = 0.3;  // mm
// The lower wall's outline: umbrella steps, and the most a point moves sideways.
constexpr int kSmoothSteps = 12;
constexpr double kMaxSmooth = 0.15;  // mm

// The trim surface over the plane, evaluated through a grid of its apices.
class TrimSurface {
 public:
  TrimSurface(const std::vector<Vec3>& apices, double radius, double floor)
      : floor_(floor),
        inv_2r_(0.5 / radius),
        support_(std::sqrt(2.0 * radius * kDrop)),
        grid_(flat(apices), support_),
        heights_(heights(apices)) {}
  // Height of the trim surface over (x, y) (plane coordinates); the floor beyond every support.
  double at(double x, double y) const {
    double f = floor_;
    grid_.for_each_within(Vec3(x, y, 0.0), [&](int i, double d) {
      f = std::max(f, heights_[static_cast<size_t>(i)] - d * d * inv_2r_);
    });
    return f;
  }

 private:
  static std::vector<Vec3> flat(const std::vector<Vec3>& a) {
    std::vector<Vec3> out;
    out.reserve(a.size());
    for (const Vec3& p : a) out.emplace_back(p.x(), p.y(), 0.0);
    return out;
  }
  static std::vector<double> heights(const std::vector<Vec3>& a) {
    std::vector<double> out;
    out.reserve(a.size());
    for (const Vec3& p : a) out.push_back(p.z());
    return out;
  }
  double floor_, inv_2r_, support_;
  detail::PointGrid grid_;
  std::vector<double> heights_;
};

std::vector<Vec3> border_apices(const Mesh& mesh, const PlaneFrame& frame, double clearance) {
  const MeshTopology topo(mesh);
  std::vector<Vec3> apices;
  for (const auto& loop : boundary_loops(mesh, topo)) {
    for (int v : loop) {
      const Vec3 l = frame.local(mesh.positions[static_cast<size_t>(v)]);
      apices.emplace_back(l.x(), l.y(), l.z() + clearance);
    }
  }
  if (apices.empty()) {
    throw TopologyError("flat base: the surface has no border (a closed scan is already a solid)");
  }
  return apices;
}

// The surface cut along the zero set of s (kept: s >= 0), its largest piece, vertices compacted.
struct Trimmed {
  Mesh mesh;
  std::vector<int> source;  ///< per output vertex: the input vertex, or -1 for a point on a cut edge
  int trimmed_faces = 0, dropped_faces = 0;
};

Trimmed cut_surface(const Mesh& surface, const std::vector<double>& s) {
  Trimmed t;
  const size_t nv = surface.positions.size();
  std::vector<int> index(nv, -1);
  std::map<std::pair<int, int>, int> edge_point;
  Mesh& m = t.mesh;
  std::vector<int> source;
  auto vertex = [&](int v) {
    if (index[static_cast<size_t>(v)] < 0) {
      index[static_cast<size_t>(v)] = m.num_vertices();
      m.positions.push_back(surface.positions[static_cast<size_t>(v)]);
      if (surface.has_colors()) m.colors.push_back(surface.colors[static_cast<size_t>(v)]);
      source.push_back(v);
    }
    return index[static_cast<size_t>(v)];
  };
  auto crossing = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto [it, inserted] = edge_point.try_emplace({key.first, key.second}, m.num_vertices());
    if (inserted) {
      const double sa = s[static_cast<size_t>(key.first)], sb = s[static_cast<size_t>(key.second)];
      const double u = sa / (sa - sb);
      const Vec3& pa = surface.positions[static_cast<size_t>(key.first)];
      const Vec3& pb = surface.positions[static_cast<size_t>(key.second)];
      m.positions.push_back(pa + u * (pb - pa));
      if (surface.has_colors())
        m.colors.push_back(surface.colors[static_cast<size_t>(u < 0.5 ? key.first : key.second)]);
      source.push_back(-1);
    }
    return it->second;
  };
  for (const Face& f : surface.faces) {
    const double sf[3] = {s[static_cast<size_t>(f[0])], s[static_cast<size_t>(f[1])],
                          s[static_cast<size_t>(f[2])]};
    if (sf[0] >= 0 && sf[1] >= 0 && sf[2] >= 0) {
      m.faces.push_back({vertex(f[0]), vertex(f[1]), vertex(f[2])});
      continue;
    }
    ++t.trimmed_faces;
    // Sutherland-Hodgman against s >= 0: keeps the face's orientation.
    int poly[4];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = f[static_cast<size_t>(k)], b = f[static_cast<size_t>((k + 1) % 3)];
      const double sa = sf[k], sb = sf[(k + 1) % 3];
      if (sa >= 0) poly[n++] = vertex(a);
      if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) poly[n++] = crossing(a, b);
    }
    if (n == 3) {
      m.faces.push_back({poly[0], poly[1], poly[2]});
    } else if (n == 4) {
      // The shorter diagonal: no needle triangles.
      auto d2 = [&](int i, int j) {
        return (m.positions[static_cast<size_t>(poly[i])] - m.positions[static_cast<size_t>(poly[j])])
            .squaredNorm();
      };
      if (d2(0, 2) <= d2(1, 3)) {
        m.faces.push_back({poly[0], poly[1], poly[2]});
        m.faces.push_back({poly[0], poly[2], poly[3]});
      } else {
        m.faces.push_back({poly[0], poly[1], poly[3]});
        m.faces.push_back({poly[1], poly[2], poly[3]});
      }
    }
  }
  // The largest piece (the arch); pieces the cut separated from it are dropped.
  const MeshTopology topo(m);
  const Components comp = connected_components(topo);
  Mesh kept;
  std::vector<int> remap(m.positions.size(), -1);
  for (size_t f = 0; f < m.faces.size(); ++f) {
    if (comp.face_component[f] != 0) {
      ++t.dropped_faces;
      continue;
    }
    Face g{};
    for (size_t k = 0; k < 3; ++k) {
      const auto v = static_cast<size_t>(m.faces[f][k]);
      if (remap[v] < 0) {
        remap[v] = kept.num_vertices();
        kept.positions.push_back(m.positions[v]);
        if (m.has_colors()) kept.colors.push_back(m.colors[v]);
        t.source.push_back(source[v]);
      }
      g[k] = remap[v];
    }
    kept.faces.push_back(g);
  }
  t.mesh = std::move(kept);
  return t;
}

}  // namespace

BasePlane base_plane(const Mesh& arch, const ArchParts& parts, const Vec3& occlusal,
                     const BaseOptions& options) {
  if (!(options.height > 0.0) || !(options.clearance > 0.0) || !(options.trim_radius > 0.0) ||
      !(options.trim_clearance >= 0.0) || occlusal.norm() < 1e-12) {
    throw InvalidInput(
        "flat base: height, clearance and trim radius must be > 0 mm, the trim clearance >= 0 mm and the "
        "occlusal direction non-zero");
  }
  BasePlane plane;
  plane.up = occlusal.normalized();
  double lowest_margin = std::numeric_limits<double>::infinity();
  for (const auto& tooth : parts.teeth) {
    for (int v : tooth.margin)
      lowest_margin = std::min(lowest_margin, plane.up.dot(arch.positions[static_cast<size_t>(v)]));
  }
  double lowest_crown = std::numeric_limits<double>::infinity(), lowest = lowest_crown;
  for (size_t v = 0; v < arch.positions.size(); ++v) {
    const double h = plane.up.dot(arch.positions[v]);
    lowest = std::min(lowest, h);
    if (v < parts.vertex_tooth.size() && parts.vertex_tooth[v] >= 0) lowest_crown = std::min(lowest_crown, h);
  }
  if (!std::isfinite(lowest_margin)) lowest_margin = lowest;
  if (!std::isfinite(lowest_crown)) lowest_crown = lowest_margin;
  // The bottom at the asked height, lower only where a crown would come within two clearances of it;
  // gum deeper than one clearance above the bottom (a palate vault) is trimmed flat by the floor.
  plane.offset = std::min(lowest_margin - options.height, lowest_crown - 2 * options.clearance);
  plane.height = lowest_margin - plane.offset;
  plane.trim_floor = plane.offset + options.clearance;
  plane.trim_radius = options.trim_radius;
  plane.trim_clearance = options.trim_clearance;
  const PlaneFrame frame(plane.up);
  plane.trim_apices = border_apices(arch, frame, options.trim_clearance);
  plane.protected_vertices.assign(arch.positions.size(), 0);
  for (size_t v = 0; v < arch.positions.size() && v < parts.vertex_tooth.size(); ++v)
    plane.protected_vertices[v] = parts.vertex_tooth[v] >= 0;
  const TrimSurface trim(plane.trim_apices, plane.trim_radius, plane.trim_floor);
  plane.min_crown_clearance = std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < arch.positions.size() && v < parts.vertex_tooth.size(); ++v) {
    if (parts.vertex_tooth[v] < 0) continue;
    const Vec3 l = frame.local(arch.positions[v]);
    plane.min_crown_clearance = std::min(plane.min_crown_clearance, l.z() - trim.at(l.x(), l.y()));
  }
  return plane;
}

double trim_height(const BasePlane& plane, const Vec3& p) {
  const PlaneFrame frame(plane.up);
  const Vec3 l = frame.local(p);
  return TrimSurface(plane.trim_apices, plane.trim_radius, plane.trim_floor).at(l.x(), l.y());
}

FlatBase add_flat_base(const Mesh& surface, const BasePlane& plane) {
  const PlaneFrame frame(plane.up);
  const std::vector<Vec3> apices =
      plane.trim_apices.empty() ? border_apices(surface, frame, plane.trim_clearance) : plane.trim_apices;
  const TrimSurface trim(apices, plane.trim_radius, plane.trim_floor);
  // s = height above the trim surface, per vertex.
  const size_t nv = surface.positions.size();
  std::vector<double> s(nv);
  for (size_t v = 0; v < nv; ++v) {
    const Vec3 l = frame.local(surface.positions[v]);
    s[v] = std::min(l.z() - trim.at(l.x(), l.y()), kFar);
  }
  // Protected vertices (crowns) are kept: one below the trim surface is put on the cut (s = 0), so the cut
  // runs through it and follows the crown's margin.
  const bool any_protected = !plane.protected_vertices.empty();
  if (any_protected && plane.protected_vertices.size() != nv) {
    throw InvalidInput(fmt::format("flat base: {} protected-vertex flags for a surface of {} vertices",
                                   plane.protected_vertices.size(), nv));
  }
  auto is_protected = [&](size_t v) { return any_protected && plane.protected_vertices[v] != 0; };
  std::vector<char> forced(nv, 0);
  for (size_t v = 0; v < nv; ++v) {
    if (is_protected(v) && s[v] < 0) {
      s[v] = 0.0;  // on the cut: the cut passes through it, no sliver beside it
      forced[v] = 1;
    }
  }
  // A vertex next to the cut (the cut crosses one of its edges within kSnap of the edge's length from
  // it) is moved along that edge onto the crossing, so the cut runs through the vertex instead of
  // leaving a sliver face. A snapped vertex the cut would pinch (kept faces on two sides, removed ones
  // between) is put back.
  std::vector<double> snap_u(nv, kSnap);
  std::vector<int> snap_to(nv, -1);
  for (const Face& f : surface.faces) {
    for (size_t k = 0; k < 3; ++k) {
      const auto a = static_cast<size_t>(f[k]), b = static_cast<size_t>(f[(k + 1) % 3]);
      if (!((s[a] < 0 && s[b] > 0) || (s[a] > 0 && s[b] < 0))) continue;
      const double u = s[a] / (s[a] - s[b]);
      const double length = (surface.positions[a] - surface.positions[b]).norm();
      if (u < snap_u[a] && u * length < kMaxSnap && !is_protected(a)) {
        snap_u[a] = u;
        snap_to[a] = static_cast<int>(b);
      }
      if (1 - u < snap_u[b] && (1 - u) * length < kMaxSnap && !is_protected(b)) {
        snap_u[b] = 1 - u;
        snap_to[b] = static_cast<int>(a);
      }
    }
  }
  FlatBase out;
  Mesh work = surface;
  std::vector<double> ss = s;
  Trimmed t;
  for (int attempt = 0; attempt < 4; ++attempt) {
    for (size_t v = 0; v < nv; ++v) {
      const bool snap = snap_to[v] >= 0;
      ss[v] = snap ? 0.0 : s[v];
      work.positions[v] =
          snap ? Vec3(surface.positions[v] +
                      snap_u[v] * (surface.positions[static_cast<size_t>(snap_to[v])] - surface.positions[v]))
               : surface.positions[v];
    }
    t = cut_surface(work, ss);
    const MeshTopology topo(t.mesh);
    bool pinched = false;
    for (int v = 0; v < t.mesh.num_vertices(); ++v) {
      const int src = t.source[static_cast<size_t>(v)];
      if (src < 0 || !topo.is_boundary_vertex(v)) continue;
      const auto u = static_cast<size_t>(src);
      if (snap_to[u] < 0 && !forced[u]) continue;
      // A manifold boundary vertex has exactly two boundary edges.
      int border_edges = 0;
      for (int f : topo.vertex_faces(v)) {
        for (int k = 0; k < 3; ++k) {
          const int e = topo.face_edge(f, k);
          const auto ev = topo.edge_vertices(e);
          if ((ev[0] == v || ev[1] == v) && topo.is_boundary_edge(e)) ++border_edges;
        }
      }
      if (border_edges != 2) {
        if (forced[u]) {
          s[u] = kProtected;  // a pinched crown vertex stays just above the cut instead
          forced[u] = 0;
        }
        snap_to[u] = -1;
        pinched = true;
      }
    }
    if (!pinched) break;
  }
  for (size_t v = 0; v < nv; ++v)
    out.max_snap = std::max(out.max_snap, (work.positions[v] - surface.positions[v]).norm());
  out.trimmed_faces = t.trimmed_faces;
  out.dropped_faces = t.dropped_faces;
  Mesh& m = t.mesh;
  const MeshTopology topo(m);
  const auto loops = boundary_loops(m, topo);
  if (loops.empty()) {
    throw TopologyError("flat base: the trimmed surface has no border; nothing to close");
  }
  out.loops = static_cast<int>(loops.size());
  out.surface_vertices = m.num_vertices();
  out.surface_faces = m.num_faces();
  // Walls in three bands per loop: cut -> 0.3 mm below it -> 0.3 mm above the bottom -> bottom, the
  // last three rings on the smoothed outline (the first band takes the cut's jags). The middle band
  // touches only wall faces, so its vertex normals are horizontal, and it is a ruled band between two
  // smooth curves: no stripes.
  constexpr double kBand = 0.3;  // mm
  out.min_wall_height = std::numeric_limits<double>::infinity();
  for (const Vec3& p : m.positions)
    out.min_wall_height = std::min(out.min_wall_height, frame.up.dot(p) - plane.offset);
  if (!(out.min_wall_height > 3 * kBand)) {
    throw InvalidInput(
        fmt::format("flat base: the bottom plane lies only {:.2f} mm below the lowest point of the surface "
                    "(at least {:.1f} "
                    "mm needed); compute the plane from this arch",
                    out.min_wall_height, 3 * kBand));
  }
  m.normals.clear();  // consumers recompute them from the faces
  // The outline of the lower wall: each loop seen along up, smoothed (umbrella steps) so that the wall
  // does not repeat the jags of the surface's cross-section (marching-cubes steps, scan noise), which
  // shade as vertical stripes. A point moves at most kMaxSmooth sideways, and only where the trim surface
  // over its new place stays above the band's top (a kept point there lies above the trim surface, so
  // above the wall); crown (protected) points and a smoothed outline that crosses itself stay as cut.
  std::vector<std::vector<Eigen::Vector2d>> raw(loops.size()), smooth(loops.size());
  for (size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    const size_t n = loop.size();
    for (int v : loop) {
      const Vec3 q = frame.local(m.positions[static_cast<size_t>(v)]);
      raw[l].emplace_back(q.x(), q.y());
    }
    std::vector<Eigen::Vector2d> c = raw[l];
    for (int step = 0; step < kSmoothSteps && n >= 3; ++step) {
      std::vector<Eigen::Vector2d> next(n);
      for (size_t k = 0; k < n; ++k) next[k] = 0.5 * c[k] + 0.25 * (c[(k + n - 1) % n] + c[(k + 1) % n]);
      c = std::move(next);
    }
    for (size_t k = 0; k < n; ++k) {
      const auto v = static_cast<size_t>(loop[k]);
      const int src = t.source[v];
      Eigen::Vector2d d = c[k] - raw[l][k];
      if (d.norm() > kMaxSmooth) d *= kMaxSmooth / d.norm();
      const double top = frame.up.dot(m.positions[v]) - kBand;
      const Eigen::Vector2d q = raw[l][k] + d;
      const bool keep_raw =
          (src >= 0 && is_protected(static_cast<size_t>(src))) || trim.at(q.x(), q.y()) < top + kBand / 2;
      c[k] = keep_raw ? raw[l][k] : q;
    }
    smooth[l] = std::move(c);
  }
  // A hole the floor cut (a palate vault deeper than bottom + clearance): its loop lies on the floor and
  // runs clockwise seen along up; it is closed by a flat cap facing up instead of walls.
  std::vector<char> floor_cap(loops.size(), 0);
  for (size_t l = 0; l < loops.size(); ++l) {
    bool on_floor = std::isfinite(plane.trim_floor);
    for (int v : loops[l])
      on_floor =
          on_floor && std::abs(frame.up.dot(m.positions[static_cast<size_t>(v)]) - plane.trim_floor) < 1e-6;
    double area = 0;
    const size_t n = raw[l].size();
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d& a = raw[l][k];
      const Eigen::Vector2d& b = raw[l][(k + 1) % n];
      area += a.x() * b.y() - a.y() * b.x();
    }
    floor_cap[l] = on_floor && area < 0;
  }
  const int surface_faces = m.num_faces();
  const int surface_vertices = m.num_vertices();
  for (int attempt = 0; attempt < 2; ++attempt) {
    std::vector<std::vector<Eigen::Vector2d>> outline;
    std::vector<size_t> walled;
    for (size_t l = 0; l < loops.size(); ++l) {
      if (floor_cap[l]) continue;
      walled.push_back(l);
      outline.push_back(attempt == 0 ? smooth[l] : raw[l]);
    }
    m.positions.resize(static_cast<size_t>(surface_vertices));
    if (m.has_colors()) m.colors.resize(static_cast<size_t>(surface_vertices));
    m.faces.resize(static_cast<size_t>(surface_faces));
    std::vector<int> bottom_index;  // per walled loop: its first bottom-ring vertex
    bool capped = true;
    for (size_t l = 0; l < loops.size(); ++l) {
      if (!floor_cap[l]) continue;
      const auto cap = triangulate_planar_loops({raw[l]});
      if (!cap) {
        capped = false;
        break;
      }
      // Counter-clockwise seen along up: faces up, against the clockwise loop.
      for (const auto& tri : *cap) {
        m.faces.push_back({loops[l][static_cast<size_t>(tri[0])], loops[l][static_cast<size_t>(tri[1])],
                           loops[l][static_cast<size_t>(tri[2])]});
      }
    }
    if (!capped)
      throw TopologyError("flat base: a hole cut by the floor crosses itself seen along the occlusal axis");
    for (size_t w = 0; w < walled.size(); ++w) {
      const size_t l = walled[w];
      const auto& loop = loops[l];
      const size_t n = loop.size();
      const int first = m.num_vertices();
      for (int r = 0; r < 3; ++r) {
        for (size_t k = 0; k < n; ++k) {
          const Vec3 p = m.positions[static_cast<size_t>(loop[k])];
          const Eigen::Vector2d& q = outline[w][k];
          const double z = r == 0 ? frame.up.dot(p) - kBand : r == 1 ? plane.offset + kBand : plane.offset;
          m.positions.push_back(q.x() * frame.e1 + q.y() * frame.e2 + z * frame.up);
          if (m.has_colors()) m.colors.push_back(m.colors[static_cast<size_t>(loop[k])]);
        }
      }
      // Walls: the loop follows its faces' orientation (a -> b), so each band runs b -> a.
      auto ring = [&](int r, size_t k) { return first + r * static_cast<int>(n) + static_cast<int>(k % n); };
      for (size_t k = 0; k < n; ++k) {
        const int a = loop[k], b = loop[(k + 1) % n];
        m.faces.push_back({b, a, ring(0, k)});
        m.faces.push_back({b, ring(0, k), ring(0, k + 1)});
        for (int r = 0; r < 2; ++r) {
          m.faces.push_back({ring(r, k + 1), ring(r, k), ring(r + 1, k)});
          m.faces.push_back({ring(r, k + 1), ring(r + 1, k), ring(r + 1, k + 1)});
        }
      }
      bottom_index.push_back(first + 2 * static_cast<int>(n));
    }
    // The bottom: the outlines' constrained Delaunay triangulation.
    const auto bottom = triangulate_planar_loops(outline);
    if (!bottom) {
      if (attempt == 0) continue;  // the smoothed outline crosses itself: the outline as cut
      throw TopologyError(
          "flat base: two points of the trimmed border project onto the same point of the base plane or "
          "the border crosses itself seen along the occlusal axis (the surface intersects itself there)");
    }
    out.smoothed_wall = attempt == 0;
    std::vector<int> to_vertex;
    for (size_t w = 0; w < walled.size(); ++w)
      for (size_t k = 0; k < loops[walled[w]].size(); ++k)
        to_vertex.push_back(bottom_index[w] + static_cast<int>(k));
    for (const auto& tri : *bottom) {
      // Counter-clockwise seen along up: reversed, so the bottom faces down.
      m.faces.push_back({to_vertex[static_cast<size_t>(tri[0])], to_vertex[static_cast<size_t>(tri[2])],
                         to_vertex[static_cast<size_t>(tri[1])]});
    }
    break;
  }
  out.mesh = std::move(m);
  return out;
}

}  // namespace orthoset
