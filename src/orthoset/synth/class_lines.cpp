#include "orthoset/synth/class_lines.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {
namespace {

// Where side(x, a, b) is zero on the straight edge p -> q (fraction from p): Illinois regula falsi.
double crossing(const Vec3& p, const Vec3& q, int a, int b, const ClassSide& side) {
  double t0 = 0, t1 = 1;
  double g0 = side(p, a, b), g1 = side(q, a, b);
  if (g0 >= 0) return 0;
  if (g1 <= 0) return 1;
  int last = 0;
  for (int it = 0; it < 12; ++it) {
    const double t = (t0 * g1 - t1 * g0) / (g1 - g0);
    const double g = side(p + t * (q - p), a, b);
    if (g == 0) return t;
    if (g < 0) {
      t0 = t, g0 = g;
      if (last < 0) g1 *= 0.5;
      last = -1;
    } else {
      t1 = t, g1 = g;
      if (last > 0) g0 *= 0.5;
      last = 1;
    }
  }
  return (t0 * g1 - t1 * g0) / (g1 - g0);
}

Vec3 face_normal(const Mesh& m, const Face& f) {
  const Vec3& a = m.positions[static_cast<size_t>(f[0])];
  return (m.positions[static_cast<size_t>(f[1])] - a).cross(m.positions[static_cast<size_t>(f[2])] - a);
}

// Whether moving vertex v to `to` keeps every face around it facing the same way and not much smaller.
bool move_is_safe(Mesh& mesh, const MeshTopology& topo, int v, const Vec3& to, const ClassLineOptions& o) {
  Vec3& p = mesh.positions[static_cast<size_t>(v)];
  const Vec3 from = p;
  bool ok = true;
  for (int f : topo.vertex_faces(v)) {
    const Face& face = mesh.faces[static_cast<size_t>(f)];
    p = from;
    const Vec3 n0 = face_normal(mesh, face);
    p = to;
    const Vec3 n1 = face_normal(mesh, face);
    const double a0 = n0.norm(), a1 = n1.norm();
    if (a1 < o.min_area * a0 || n0.dot(n1) < o.min_cos * a0 * a1) {
      ok = false;
      break;
    }
  }
  p = from;
  return ok;
}

}  // namespace

ClassLines split_along_class_lines(Mesh& mesh, std::vector<int>& cls, const ClassSide& side,
                                   const ClassLineOptions& o) {
  if (cls.size() != mesh.positions.size()) {
    throw InvalidInput("split_along_class_lines: one class per vertex is needed");
  }
  const MeshTopology topo(mesh);
  const int ne = topo.num_edges();
  auto P = [&](int v) -> const Vec3& { return mesh.positions[static_cast<size_t>(v)]; };
  auto C = [&](int v) { return cls[static_cast<size_t>(v)]; };
  std::vector<double> t(static_cast<size_t>(ne), -1);  // crossing, as a fraction from edge_vertices[0]
  for (int e = 0; e < ne; ++e) {
    const auto [u, v] = topo.edge_vertices(e);
    if (C(u) < 0 || C(v) < 0 || C(u) == C(v)) continue;
    t[static_cast<size_t>(e)] = crossing(P(u), P(v), C(u), C(v), side);
  }

  ClassLines out;
  // 1. Ends near the line move onto it, nearest first.
  std::vector<std::tuple<double, int, int>> near;  // (fraction from the vertex, vertex, edge)
  for (int e = 0; e < ne; ++e) {
    const double te = t[static_cast<size_t>(e)];
    if (te < 0) continue;
    const auto [u, v] = topo.edge_vertices(e);
    if (te < o.snap) near.emplace_back(te, u, e);
    if (1 - te < o.snap) near.emplace_back(1 - te, v, e);
  }
  std::sort(near.begin(), near.end());
  for (const auto& [f, v, e] : near) {
    const auto ev = topo.edge_vertices(e);
    const int w = ev[0] == v ? ev[1] : ev[0];
    if (C(v) < 0 || C(w) < 0) continue;  // already on the line, or the edge no longer crosses
    const Vec3 to = P(v) + f * (P(w) - P(v));
    if (!move_is_safe(mesh, topo, v, to, o)) continue;
    mesh.positions[static_cast<size_t>(v)] = to;
    out.vertices.push_back(v);
    out.classes.push_back(ev[0] == v ? std::array{C(v), C(w)} : std::array{C(w), C(v)});
    cls[static_cast<size_t>(v)] = -1;
    ++out.moved;
  }

  // 2. The other crossing edges are split at the crossing.
  std::vector<int> split(static_cast<size_t>(ne), -1);
  for (int e = 0; e < ne; ++e) {
    const double te = t[static_cast<size_t>(e)];
    if (te < 0) continue;
    const auto [u, v] = topo.edge_vertices(e);
    if (C(u) < 0 || C(v) < 0) continue;
    const int m = mesh.num_vertices();
    mesh.positions.push_back(P(u) + te * (P(v) - P(u)));
    split[static_cast<size_t>(e)] = m;
    out.vertices.push_back(m);
    out.classes.push_back({C(u), C(v)});
  }
  cls.resize(mesh.positions.size(), -1);

  // 3. Faces across split edges, re-triangulated in their own order (orientation kept).
  std::vector<Face> faces;
  faces.reserve(mesh.faces.size() + 2 * out.vertices.size());
  auto shorter = [&](int a, int c, int b, int d) {  // whether diagonal a-c is no longer than b-d
    return (P(a) - P(c)).squaredNorm() <= (P(b) - P(d)).squaredNorm();
  };
  for (int fi = 0; fi < topo.num_faces(); ++fi) {
    const Face& f = mesh.faces[static_cast<size_t>(fi)];
    std::array<int, 3> m{};
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      m[static_cast<size_t>(k)] = split[static_cast<size_t>(topo.face_edge(fi, k))];
      count += m[static_cast<size_t>(k)] >= 0 ? 1 : 0;
    }
    if (count == 0) {
      faces.push_back(f);
      continue;
    }
    if (count == 3) {  // three classes meet inside the face
      faces.push_back({f[0], m[0], m[2]});
      faces.push_back({m[0], f[1], m[1]});
      faces.push_back({m[2], m[1], f[2]});
      faces.push_back({m[0], m[1], m[2]});
      continue;
    }
    // Rotate so that edge 0 (corner 0 -> 1) is split, and for two splits also edge 1 (1 -> 2).
    int r = 0;
    if (count == 1) {
      while (m[static_cast<size_t>(r)] < 0) ++r;
    } else {
      while (!(m[static_cast<size_t>(r)] >= 0 && m[static_cast<size_t>((r + 1) % 3)] >= 0)) ++r;
    }
    const int a = f[static_cast<size_t>(r)], b = f[static_cast<size_t>((r + 1) % 3)],
              c = f[static_cast<size_t>((r + 2) % 3)];
    const int m0 = m[static_cast<size_t>(r)], m1 = m[static_cast<size_t>((r + 1) % 3)];
    if (count == 1) {
      faces.push_back({a, m0, c});
      faces.push_back({m0, b, c});
    } else {  // corner b cut off by m0 - m1; the quad a, m0, m1, c split along its shorter diagonal
      faces.push_back({m0, b, m1});
      if (shorter(a, m1, m0, c)) {
        faces.push_back({a, m0, m1});
        faces.push_back({a, m1, c});
      } else {
        faces.push_back({a, m0, c});
        faces.push_back({m0, m1, c});
      }
    }
  }
  mesh.faces = std::move(faces);
  return out;
}

int move_off_class_lines(Mesh& mesh, const std::vector<int>& cls, const ClassSide& side,
                         const ClassRelocate& relocate, double max_move, const ClassLineOptions& o) {
  if (cls.size() != mesh.positions.size()) {
    throw InvalidInput("move_off_class_lines: one class per vertex is needed");
  }
  const MeshTopology topo(mesh);
  int moved = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const int a = cls[static_cast<size_t>(v)];
    if (a < 0) continue;
    const Vec3 x = mesh.positions[static_cast<size_t>(v)];
    double nearest = o.snap, value = 0;
    int other = -1;
    for (int w : topo.vertex_neighbors(v)) {
      const int b = cls[static_cast<size_t>(w)];
      if (b < 0 || b == a) continue;
      const double gv = side(x, a, b), gw = side(mesh.positions[static_cast<size_t>(w)], a, b);
      if (!(gw > gv) || gv >= 0) continue;
      const double t = -gv / (gw - gv);
      if (t < nearest) nearest = t, other = b, value = gv - (o.snap - t) * (gw - gv);
    }
    if (other < 0) continue;
    const Vec3 to = relocate(x, a, other, value);
    if (!((to - x).norm() <= max_move) || !move_is_safe(mesh, topo, v, to, o)) continue;
    mesh.positions[static_cast<size_t>(v)] = to;
    ++moved;
  }
  return moved;
}

int relax_vertices(Mesh& mesh, const std::vector<char>& movable,
                   const std::function<Vec3(int v, const Vec3& x)>& to_surface,
                   const std::function<bool(int v, const Vec3& x)>& keeps, int iterations,
                   const ClassLineOptions& o) {
  if (movable.size() != mesh.positions.size()) {
    throw InvalidInput("relax_vertices: one flag per vertex is needed");
  }
  const MeshTopology topo(mesh);
  int moves = 0;
  for (int it = 0; it < iterations; ++it) {
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (!movable[static_cast<size_t>(v)] || topo.is_boundary_vertex(v)) continue;
      const Vec3 x = mesh.positions[static_cast<size_t>(v)];
      Vec3 n = Vec3::Zero(), mean = Vec3::Zero();
      for (int f : topo.vertex_faces(v)) n += face_normal(mesh, mesh.faces[static_cast<size_t>(f)]);
      const auto nbrs = topo.vertex_neighbors(v);
      if (nbrs.empty() || n.squaredNorm() == 0) continue;
      for (int w : nbrs) mean += mesh.positions[static_cast<size_t>(w)];
      mean /= static_cast<double>(nbrs.size());
      n.normalize();
      const Vec3 to = to_surface(v, mean - (mean - x).dot(n) * n);
      if (!keeps(v, to) || !move_is_safe(mesh, topo, v, to, o)) continue;
      mesh.positions[static_cast<size_t>(v)] = to;
      ++moves;
    }
  }
  return moves;
}

}  // namespace orthoset
