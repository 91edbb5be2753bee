#include "orthoset/mesh/topology.hpp"

#include <algorithm>
#include <numeric>

#include "orthoset/mesh/error.hpp"

namespace orthoset {
namespace {

// Fills CSR `offsets` / `list` with the (key, value) pairs that `pairs(emit)` emits by calling
// emit(key, value), keys in [0, n): a counting sort, each key's values in the order they were emitted.
template <class Pairs>
void fill_csr(size_t n, const Pairs& pairs, std::vector<int>& offsets, std::vector<int>& list) {
  offsets.assign(n + 1, 0);
  pairs([&](int key, int) { ++offsets[static_cast<size_t>(key) + 1]; });
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  list.resize(static_cast<size_t>(offsets[n]));
  std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
  pairs([&](int key, int value) { list[static_cast<size_t>(cursor[static_cast<size_t>(key)]++)] = value; });
}

}  // namespace

MeshTopology::MeshTopology(const Mesh& mesh) : num_vertices_(mesh.num_vertices()) {
  const size_t nf = mesh.faces.size();
  const auto nv = static_cast<size_t>(num_vertices_);
  // Half-edges bucketed by their smaller vertex (a counting sort, in face order), then each bucket sorted
  // by the larger vertex, stably: the order (smaller, larger, face) that numbers the edges.
  struct HalfEdge {
    int b, face, corner;
  };
  std::vector<int> start(nv + 1, 0);
  for (size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces[f][static_cast<size_t>(k)];
      const int b = mesh.faces[f][static_cast<size_t>((k + 1) % 3)];
      if (a < 0 || a >= num_vertices_ || b < 0 || b >= num_vertices_) {
        throw InvalidInput("MeshTopology: face index out of range");
      }
      ++start[static_cast<size_t>(std::min(a, b)) + 1];
    }
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<HalfEdge> half(nf * 3);
  {
    std::vector<int> cursor(start.begin(), start.end() - 1);
    for (size_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.faces[f][static_cast<size_t>(k)];
        const int b = mesh.faces[f][static_cast<size_t>((k + 1) % 3)];
        half[static_cast<size_t>(cursor[static_cast<size_t>(std::min(a, b))]++)] = {std::max(a, b),
                                                                                    static_cast<int>(f), k};
      }
    }
  }
  face_edges_.assign(nf, {-1, -1, -1});
  edge_vertices_.reserve(nf * 3 / 2 + nv);
  edge_face_offsets_.reserve(nf * 3 / 2 + nv + 1);
  edge_face_offsets_.push_back(0);
  edge_face_list_.resize(nf * 3);
  size_t slot = 0;
  for (size_t a = 0; a < nv; ++a) {
    const auto first = half.begin() + start[a], last = half.begin() + start[a + 1];
    // Buckets are small (about three half-edges): insertion sort, stable.
    for (auto it = first; it != last; ++it)
      for (auto j = it; j != first && std::prev(j)->b > j->b; --j) std::iter_swap(j, std::prev(j));
    for (auto it = first; it != last;) {
      const int e = static_cast<int>(edge_vertices_.size());
      edge_vertices_.push_back({static_cast<int>(a), it->b});
      const int b = it->b;
      for (; it != last && it->b == b; ++it) {
        face_edges_[static_cast<size_t>(it->face)][static_cast<size_t>(it->corner)] = e;
        edge_face_list_[slot++] = it->face;
      }
      edge_face_offsets_.push_back(static_cast<int>(slot));
    }
  }
  // Neighbours ascending: of each vertex first the smaller ends of its edges (in edge order, so
  // ascending), then the larger ones (ascending within its bucket).
  fill_csr(
      nv,
      [&](auto emit) {
        for (const auto& [a, b] : edge_vertices_) emit(b, a);
        for (const auto& [a, b] : edge_vertices_) emit(a, b);
      },
      vertex_neighbor_offsets_, vertex_neighbor_list_);
  fill_csr(
      nv,
      [&](auto emit) {
        for (size_t f = 0; f < nf; ++f)
          for (int v : mesh.faces[f]) emit(v, static_cast<int>(f));
      },
      vertex_face_offsets_, vertex_face_list_);
  boundary_vertex_.assign(nv, 0);
  for (int e = 0; e < num_edges(); ++e)
    if (is_boundary_edge(e)) {
      boundary_vertex_[static_cast<size_t>(edge_vertices_[static_cast<size_t>(e)][0])] = 1;
      boundary_vertex_[static_cast<size_t>(edge_vertices_[static_cast<size_t>(e)][1])] = 1;
    }
}

int MeshTopology::face_neighbor(int f, int k) const {
  const auto faces = edge_faces(face_edge(f, k));
  if (faces.size() != 2) return -1;
  return faces[0] == f ? faces[1] : faces[0];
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
