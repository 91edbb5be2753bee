#include "orthoset/mesh/topology.hpp"

#include <algorithm>
#include <numeric>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

// Fill CSR offsets/list from (key, value) pairs with keys in [0, n).
void build_csr(int n, const std::vector<std::pair<int, int>>& pairs, std::vector<int>& offsets,
               std::vector<int>& list) {
  offsets.assign(static_cast<size_t>(n) + 1, 0);
  for (const auto& [k, v] : pairs) ++offsets[static_cast<size_t>(k) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  list.resize(pairs.size());
  std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
  for (const auto& [k, v] : pairs) list[static_cast<size_t>(cursor[static_cast<size_t>(k)]++)] = v;
}

}  // namespace

MeshTopology::MeshTopology(const Mesh& mesh) : num_vertices_(mesh.num_vertices()) {
  const size_t nf = mesh.faces.size();
  // Sort half-edges by their undirected key to number the edges.
  struct HalfEdge {
    int a, b, face, corner;
  };
  std::vector<HalfEdge> half(nf * 3);
  for (size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      int a = mesh.faces[f][static_cast<size_t>(k)];
      int b = mesh.faces[f][static_cast<size_t>((k + 1) % 3)];
      if (a < 0 || a >= num_vertices_ || b < 0 || b >= num_vertices_) {
        throw InvalidInput("MeshTopology: face index out of range");
      }
      if (a > b) std::swap(a, b);
      half[f * 3 + static_cast<size_t>(k)] = {a, b, static_cast<int>(f), k};
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.face < y.face);
  });
  face_edges_.assign(nf, {-1, -1, -1});
  std::vector<std::pair<int, int>> edge_face_pairs;
  edge_face_pairs.reserve(half.size());
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    const int e = static_cast<int>(edge_vertices_.size());
    edge_vertices_.push_back({half[i].a, half[i].b});
    while (j < half.size() && half[j].a == half[i].a && half[j].b == half[i].b) {
      face_edges_[static_cast<size_t>(half[j].face)][static_cast<size_t>(half[j].corner)] = e;
      edge_face_pairs.emplace_back(e, half[j].face);
      ++j;
    }
    i = j;
  }
  build_csr(num_edges(), edge_face_pairs, edge_face_offsets_, edge_face_list_);

  std::vector<std::pair<int, int>> vv, vf;
  vv.reserve(edge_vertices_.size() * 2);
  for (const auto& [a, b] : edge_vertices_) {
    vv.emplace_back(a, b);
    vv.emplace_back(b, a);
  }
  std::sort(vv.begin(), vv.end());
  build_csr(num_vertices_, vv, vertex_neighbor_offsets_, vertex_neighbor_list_);
  vf.reserve(nf * 3);
  for (size_t f = 0; f < nf; ++f) {
    for (int v : mesh.faces[f]) vf.emplace_back(v, static_cast<int>(f));
  }
  build_csr(num_vertices_, vf, vertex_face_offsets_, vertex_face_list_);
}

std::span<const int> MeshTopology::edge_faces(int e) const {
  const auto b = static_cast<size_t>(edge_face_offsets_[static_cast<size_t>(e)]);
  const auto n = static_cast<size_t>(edge_face_offsets_[static_cast<size_t>(e) + 1]) - b;
  return {edge_face_list_.data() + b, n};
}

int MeshTopology::face_neighbor(int f, int k) const {
  const auto faces = edge_faces(face_edge(f, k));
  if (faces.size() != 2) return -1;
  return faces[0] == f ? faces[1] : faces[0];
}

std::span<const int> MeshTopology::vertex_neighbors(int v) const {
  const auto b = static_cast<size_t>(vertex_neighbor_offsets_[static_cast<size_t>(v)]);
  const auto n = static_cast<size_t>(vertex_neighbor_offsets_[static_cast<size_t>(v) + 1]) - b;
  return {vertex_neighbor_list_.data() + b, n};
}

std::span<const int> MeshTopology::vertex_faces(int v) const {
  const auto b = static_cast<size_t>(vertex_face_offsets_[static_cast<size_t>(v)]);
  const auto n = static_cast<size_t>(vertex_face_offsets_[static_cast<size_t>(v) + 1]) - b;
  return {vertex_face_list_.data() + b, n};
}

bool MeshTopology::is_boundary_vertex(int v) const {
  for (int f : vertex_faces(v)) {
    for (int k = 0; k < 3; ++k) {
      const auto [a, b] = edge_vertices(face_edge(f, k));
      if ((a == v || b == v) && is_boundary_edge(face_edge(f, k))) return true;
    }
  }
  return false;
}

std::vector<std::vector<int>> boundary_loops(const Mesh& mesh, const MeshTopology& topo) {
  // Directed boundary half-edges a->b in face orientation; follow next from b.
  std::vector<std::vector<std::pair<int, int>>> out(
      static_cast<size_t>(topo.num_vertices()));  // v -> (next, edge)
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (!topo.is_boundary_edge(e)) continue;
    const int f = topo.edge_faces(e)[0];
    for (int k = 0; k < 3; ++k) {
      if (topo.face_edge(f, k) == e) {
        const int a = mesh.faces[static_cast<size_t>(f)][static_cast<size_t>(k)];
        const int b = mesh.faces[static_cast<size_t>(f)][static_cast<size_t>((k + 1) % 3)];
        out[static_cast<size_t>(a)].emplace_back(b, e);
      }
    }
  }
  std::vector<char> used(static_cast<size_t>(topo.num_edges()), 0);
  std::vector<std::vector<int>> loops;
  for (int v0 = 0; v0 < topo.num_vertices(); ++v0) {
    for (const auto& [n0, e0] : out[static_cast<size_t>(v0)]) {
      if (used[static_cast<size_t>(e0)]) continue;
      std::vector<int> loop{v0};
      used[static_cast<size_t>(e0)] = 1;
      int v = n0;
      while (v != v0) {
        loop.push_back(v);
        int next_e = -1, next_v = -1;
        for (const auto& [n, e] : out[static_cast<size_t>(v)]) {
          if (!used[static_cast<size_t>(e)]) {
            next_e = e;
            next_v = n;
            break;
          }
        }
        if (next_e < 0) break;  // open chain (non-manifold or inconsistent orientation)
        used[static_cast<size_t>(next_e)] = 1;
        v = next_v;
      }
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

Components connected_components(const MeshTopology& topo) {
  const int nf = topo.num_faces();
  Components c;
  c.face_component.assign(static_cast<size_t>(nf), -1);
  std::vector<int> sizes, stack;
  for (int seed = 0; seed < nf; ++seed) {
    if (c.face_component[static_cast<size_t>(seed)] >= 0) continue;
    const int id = c.count++;
    int size = 0;
    stack.push_back(seed);
    c.face_component[static_cast<size_t>(seed)] = id;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      ++size;
      for (int k = 0; k < 3; ++k) {
        for (int g : topo.edge_faces(topo.face_edge(f, k))) {
          if (c.face_component[static_cast<size_t>(g)] < 0) {
            c.face_component[static_cast<size_t>(g)] = id;
            stack.push_back(g);
          }
        }
      }
    }
    sizes.push_back(size);
  }
  // Renumber so that the largest component is 0.
  std::vector<int> order(static_cast<size_t>(c.count));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return sizes[static_cast<size_t>(a)] > sizes[static_cast<size_t>(b)];
  });
  std::vector<int> rank(static_cast<size_t>(c.count));
  for (int i = 0; i < c.count; ++i) rank[static_cast<size_t>(order[static_cast<size_t>(i)])] = i;
  for (int& id : c.face_component) id = rank[static_cast<size_t>(id)];
  return c;
}

ManifoldReport manifold_report(const Mesh& mesh, const MeshTopology& topo) {
  ManifoldReport r;
  for (int e = 0; e < topo.num_edges(); ++e) {
    const auto faces = topo.edge_faces(e);
    if (faces.size() == 1) ++r.boundary_edges;
    if (faces.size() > 2) ++r.non_manifold_edges;
    if (faces.size() == 2) {
      // Consistent orientation: the two faces traverse the edge in opposite directions.
      const auto [a, b] = topo.edge_vertices(e);
      int dir[2] = {0, 0};
      for (int i = 0; i < 2; ++i) {
        const Face& fc = mesh.faces[static_cast<size_t>(faces[static_cast<size_t>(i)])];
        for (int k = 0; k < 3; ++k) {
          if (fc[static_cast<size_t>(k)] == a && fc[static_cast<size_t>((k + 1) % 3)] == b) dir[i] = 1;
          if (fc[static_cast<size_t>(k)] == b && fc[static_cast<size_t>((k + 1) % 3)] == a) dir[i] = -1;
        }
      }
      if (dir[0] == dir[1]) ++r.inconsistent_edges;
    }
  }
  // Non-manifold vertices: the faces around v must form a single fan (connected through edges at v).
  std::vector<int> local;
  for (int v = 0; v < topo.num_vertices(); ++v) {
    const auto faces = topo.vertex_faces(v);
    if (faces.empty()) {
      ++r.isolated_vertices;
      continue;
    }
    // Union faces of the fan through shared edges incident to v.
    local.assign(faces.begin(), faces.end());
    std::vector<int> parent(local.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
      while (parent[static_cast<size_t>(x)] != x)
        x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      return x;
    };
    for (size_t i = 0; i < local.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        const int e = topo.face_edge(local[i], k);
        const auto [a, b] = topo.edge_vertices(e);
        if (a != v && b != v) continue;
        for (int g : topo.edge_faces(e)) {
          const auto it = std::find(local.begin(), local.end(), g);
          if (it != local.end())
            parent[static_cast<size_t>(find(static_cast<int>(i)))] =
                find(static_cast<int>(it - local.begin()));
        }
      }
    }
    int roots = 0;
    for (size_t i = 0; i < local.size(); ++i) roots += find(static_cast<int>(i)) == static_cast<int>(i);
    if (roots > 1) ++r.non_manifold_vertices;
  }
  for (const Face& f : mesh.faces) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
      ++r.degenerate_faces;
      continue;
    }
    const Vec3& a = mesh.positions[static_cast<size_t>(f[0])];
    if ((mesh.positions[static_cast<size_t>(f[1])] - a)
            .cross(mesh.positions[static_cast<size_t>(f[2])] - a)
            .squaredNorm() == 0.0) {
      ++r.degenerate_faces;
    }
  }
  r.boundary_loops = static_cast<int>(boundary_loops(mesh, topo).size());
  r.components = connected_components(topo).count;
  return r;
}

}  // namespace orthoset
