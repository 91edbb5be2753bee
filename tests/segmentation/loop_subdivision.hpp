// Test helper: Loop subdivision of a labelled scan, so that a real 16k-face scan can be measured at the
// resolution of a full intra-oral scan (each level: 4x the faces, half the edge length) with its labels
// carried over. Not part of the library: real scans come fine from the scanner.
#pragma once

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "orthoset/mesh/mesh.hpp"

namespace orthoset::test {

/// How an edge-midpoint vertex is labelled when its two end vertices' labels differ.
enum class SplitLabel {
  kSmaller,  ///< the smaller label: the gingiva (0) wins a gum/tooth edge (the corpus' own tie rule)
  kLarger,   ///< the larger label: the tooth wins a gum/tooth edge
  kHalf,     ///< either end's, half the edges each (a hash of the two indices): the outline stays midway
};

struct LabelledMesh {
  Mesh mesh;
  std::vector<int> labels;  ///< one per vertex (FDI, 0 = gingiva)
};

/// One level of Loop subdivision (Loop 1987): an edge with two faces gets 3/8 of its ends and 1/8 of the
/// two opposite vertices, an old interior vertex of valence n keeps 1 - n beta of itself (beta = 3/16 for
/// n = 3, else 3/(8n)); a border or non-manifold edge is split at its midpoint and a border vertex with
/// two border neighbours moves to 3/4 itself + 1/8 each (others stay). Old vertices keep their index and
/// label; an edge vertex takes its ends' label, or the one `rule` picks when they differ. O(F).
inline LabelledMesh loop_subdivide(const LabelledMesh& in, SplitLabel rule) {
  const auto& pos = in.mesh.positions;
  const size_t nv = pos.size();
  struct Edge {
    int a, b, faces = 0, opp[2] = {-1, -1}, mid = -1;
  };
  std::vector<Edge> edges;
  std::unordered_map<std::uint64_t, int> index;
  index.reserve(in.mesh.faces.size() * 2);
  auto edge_of = [&](int a, int b) {
    const auto key =
        (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
    auto [it, added] = index.try_emplace(key, static_cast<int>(edges.size()));
    if (added) edges.push_back({std::min(a, b), std::max(a, b)});
    return it->second;
  };
  std::vector<std::array<int, 3>> face_edges(in.mesh.faces.size());
  for (size_t f = 0; f < in.mesh.faces.size(); ++f) {
    const Face& t = in.mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const int e = edge_of(t[static_cast<size_t>(k)], t[static_cast<size_t>((k + 1) % 3)]);
      Edge& ed = edges[static_cast<size_t>(e)];
      if (ed.faces < 2) ed.opp[ed.faces] = t[static_cast<size_t>((k + 2) % 3)];
      ++ed.faces;
      face_edges[f][static_cast<size_t>(k)] = e;
    }
  }
  LabelledMesh out;
  out.mesh.positions.resize(nv + edges.size());
  out.labels.resize(nv + edges.size());
  // Old vertices: neighbour sums over all edges, border neighbours over border edges.
  std::vector<Vec3> ring(nv, Vec3::Zero()), border(nv, Vec3::Zero());
  std::vector<int> valence(nv, 0), border_count(nv, 0);
  for (const Edge& e : edges) {
    const auto a = static_cast<size_t>(e.a), b = static_cast<size_t>(e.b);
    ring[a] += pos[b], ring[b] += pos[a], ++valence[a], ++valence[b];
    if (e.faces != 2) border[a] += pos[b], border[b] += pos[a], ++border_count[a], ++border_count[b];
  }
  for (size_t v = 0; v < nv; ++v) {
    Vec3 p = pos[v];
    if (border_count[v] == 0 && valence[v] >= 3) {
      const double n = valence[v], beta = valence[v] == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * n);
      p = (1 - n * beta) * pos[v] + beta * ring[v];
    } else if (border_count[v] == 2) {
      p = 0.75 * pos[v] + 0.125 * border[v];
    }
    out.mesh.positions[v] = p;
    out.labels[v] = in.labels[v];
  }
  for (size_t i = 0; i < edges.size(); ++i) {
    Edge& e = edges[i];
    e.mid = static_cast<int>(nv + i);
    const Vec3& pa = pos[static_cast<size_t>(e.a)];
    const Vec3& pb = pos[static_cast<size_t>(e.b)];
    out.mesh.positions[nv + i] =
        e.faces == 2 ? Vec3(0.375 * (pa + pb) +
                            0.125 * (pos[static_cast<size_t>(e.opp[0])] + pos[static_cast<size_t>(e.opp[1])]))
                     : Vec3(0.5 * (pa + pb));
    const int la = in.labels[static_cast<size_t>(e.a)], lb = in.labels[static_cast<size_t>(e.b)];
    const std::uint32_t hash =
        (static_cast<std::uint32_t>(e.a) * 2654435761u) ^ (static_cast<std::uint32_t>(e.b) * 40503u);
    const int half = (hash >> 7) & 1u ? la : lb;
    out.labels[nv + i] = la == lb                       ? la
                         : rule == SplitLabel::kSmaller ? std::min(la, lb)
                         : rule == SplitLabel::kLarger  ? std::max(la, lb)
                                                        : half;
  }
  out.mesh.faces.reserve(4 * in.mesh.faces.size());
  for (size_t f = 0; f < in.mesh.faces.size(); ++f) {
    const Face& t = in.mesh.faces[f];
    const int m0 = edges[static_cast<size_t>(face_edges[f][0])].mid;  // t0-t1
    const int m1 = edges[static_cast<size_t>(face_edges[f][1])].mid;  // t1-t2
    const int m2 = edges[static_cast<size_t>(face_edges[f][2])].mid;  // t2-t0
    out.mesh.faces.push_back({t[0], m0, m2});
    out.mesh.faces.push_back({m0, t[1], m1});
    out.mesh.faces.push_back({m2, m1, t[2]});
    out.mesh.faces.push_back({m0, m1, m2});
  }
  return out;
}

/// Instances 1..n in ascending FDI order, as the corpus numbers them (0 = gingiva).
inline std::vector<int> instances_of(const std::vector<int>& labels) {
  std::vector<int> teeth;
  for (int l : labels)
    if (l > 0) teeth.push_back(l);
  std::sort(teeth.begin(), teeth.end());
  teeth.erase(std::unique(teeth.begin(), teeth.end()), teeth.end());
  std::vector<int> out(labels.size(), 0);
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] > 0)
      out[v] = 1 + static_cast<int>(std::lower_bound(teeth.begin(), teeth.end(), labels[v]) - teeth.begin());
  return out;
}

}  // namespace orthoset::test
