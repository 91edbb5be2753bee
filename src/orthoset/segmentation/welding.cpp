#include "orthoset/segmentation/welding.hpp"

#include <algorithm>
#include <array>
#include <numeric>

namespace orthoset {

WeldedMesh weld_duplicate_vertices(const Mesh& mesh) {
  WeldedMesh out;
  const int n = mesh.num_vertices();
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int v) {
    const Vec3& p = mesh.positions[static_cast<size_t>(v)];
    return std::array<double, 3>{p.x(), p.y(), p.z()};
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  out.to_welded.assign(static_cast<size_t>(n), -1);
  // Welded vertices keep the input order of their first representative.
  std::vector<int> rep(static_cast<size_t>(n));
  for (size_t i = 0; i < order.size(); ++i) {
    const int v = order[i];
    rep[static_cast<size_t>(v)] =
        (i > 0 && key(order[i - 1]) == key(v)) ? rep[static_cast<size_t>(order[i - 1])] : v;
  }
  for (int v = 0; v < n; ++v) {
    const int r = rep[static_cast<size_t>(v)];
    if (r == v) {
      out.to_welded[static_cast<size_t>(v)] = out.mesh.num_vertices();
      out.mesh.positions.push_back(mesh.positions[static_cast<size_t>(v)]);
    }
  }
  for (int v = 0; v < n; ++v) {
    const int r = rep[static_cast<size_t>(v)];
    if (r != v) {
      out.to_welded[static_cast<size_t>(v)] = out.to_welded[static_cast<size_t>(std::min(r, v))];
      ++out.merged;
    }
  }
  for (const Face& f : mesh.faces) {
    const Face g{out.to_welded[static_cast<size_t>(f[0])], out.to_welded[static_cast<size_t>(f[1])],
                 out.to_welded[static_cast<size_t>(f[2])]};
    if (g[0] != g[1] && g[1] != g[2] && g[0] != g[2]) out.mesh.faces.push_back(g);
  }
  return out;
}

std::vector<int> unweld(const std::vector<int>& welded_values, const std::vector<int>& to_welded) {
  std::vector<int> out(to_welded.size());
  for (size_t v = 0; v < to_welded.size(); ++v) out[v] = welded_values[static_cast<size_t>(to_welded[v])];
  return out;
}

std::vector<int> to_welded_by_faces(const std::vector<int>& welded_values, const std::vector<int>& to_welded,
                                    const Mesh& input) {
  std::vector<int> out = to_welded;
  std::vector<int> copies(welded_values.size(), 0);
  for (int w : to_welded) ++copies[static_cast<size_t>(w)];
  // Per seam copy: (value, faces voting for it, a welded vertex of such a face carrying it).
  struct Vote {
    int value, count, source;
  };
  std::vector<std::vector<Vote>> votes(to_welded.size());
  for (const Face& f : input.faces) {
    const std::array<int, 3> w{to_welded[static_cast<size_t>(f[0])], to_welded[static_cast<size_t>(f[1])],
                               to_welded[static_cast<size_t>(f[2])]};
    // The face's value: that of its vertices off the seam (they lie on the face's own side) where they
    // agree, else (every vertex on a seam) the value at least two of its vertices hold.
    int value = 0, source = -1, off = 0;
    bool agree = true;
    for (int k : w)
      if (copies[static_cast<size_t>(k)] < 2) {
        const int x = welded_values[static_cast<size_t>(k)];
        if (off++ == 0)
          value = x, source = k;
        else
          agree = agree && x == value;
      }
    if (!agree) continue;  // off the seam, two values: no vote
    if (off == 0)
      for (int a = 0; a < 3 && source < 0; ++a)
        for (int b = a + 1; b < 3; ++b)
          if (welded_values[static_cast<size_t>(w[static_cast<size_t>(a)])] ==
              welded_values[static_cast<size_t>(w[static_cast<size_t>(b)])]) {
            source = w[static_cast<size_t>(a)];
            value = welded_values[static_cast<size_t>(source)];
            break;
          }
    if (source < 0) continue;  // on the seam, three values: no vote
    for (int v : f) {
      if (copies[static_cast<size_t>(to_welded[static_cast<size_t>(v)])] < 2) continue;
      std::vector<Vote>& mine = votes[static_cast<size_t>(v)];
      auto it = std::find_if(mine.begin(), mine.end(), [&](const Vote& x) { return x.value == value; });
      if (it == mine.end())
        mine.push_back({value, 1, source});
      else
        ++it->count;
    }
  }
  for (size_t v = 0; v < votes.size(); ++v) {
    const std::vector<Vote>& mine = votes[v];
    if (mine.empty()) continue;
    const int own = welded_values[static_cast<size_t>(to_welded[v])];
    int own_count = 0;
    const Vote* best = &mine.front();
    for (const Vote& x : mine) {
      if (x.value == own) own_count = x.count;
      if (x.count > best->count) best = &x;
    }
    if (best->value != own && best->count > own_count) out[v] = best->source;
  }
  return out;
}

}  // namespace orthoset
