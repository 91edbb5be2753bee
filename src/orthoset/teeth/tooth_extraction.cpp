#include "orthoset/teeth/tooth_extraction.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {
namespace {

// Edge-connected components of the faces whose label satisfies `member`; returns component per face
// (-1 for non-members) and the size of each component.
template <class Member>
int label_components(const MeshTopology& topo, const Member& member, std::vector<int>& comp,
                     std::vector<int>& sizes) {
  const int nf = topo.num_faces();
  comp.assign(static_cast<size_t>(nf), -1);
  sizes.clear();
  std::vector<int> stack;
  for (int f0 = 0; f0 < nf; ++f0) {
    if (comp[static_cast<size_t>(f0)] >= 0 || !member(f0)) continue;
    const int c = static_cast<int>(sizes.size());
    sizes.push_back(0);
    stack.assign(1, f0);
    comp[static_cast<size_t>(f0)] = c;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      ++sizes[static_cast<size_t>(c)];
      for (int k = 0; k < 3; ++k) {
        for (int g : topo.edge_faces(topo.face_edge(f, k))) {
          if (comp[static_cast<size_t>(g)] < 0 && member(g)) {
            comp[static_cast<size_t>(g)] = c;
            stack.push_back(g);
          }
        }
      }
    }
  }
  return static_cast<int>(sizes.size());
}

// Number of fans formed around vertex v by its incident faces with label `label`; when `fan_of` is
// given, it receives the faces and their fan representative (parallel arrays).
int fan_count(const Mesh& mesh, const MeshTopology& topo, const std::vector<int>& face_label, int v,
              int label, std::vector<std::pair<int, int>>* fan_of = nullptr) {
  const auto vf = topo.vertex_faces(v);
  std::vector<int> faces;
  for (int f : vf) {
    if (face_label[static_cast<size_t>(f)] == label) faces.push_back(f);
  }
  if (faces.size() <= 1) return static_cast<int>(faces.size());
  std::vector<int> parent(faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[static_cast<size_t>(i)] != i)
      i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    return i;
  };
  for (size_t i = 0; i < faces.size(); ++i) {
    const int f = faces[i];
    const Face& fv = mesh.faces[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k) {
      if (fv[static_cast<size_t>(k)] != v && fv[static_cast<size_t>((k + 1) % 3)] != v) continue;
      for (int g : topo.edge_faces(topo.face_edge(f, k))) {
        if (g == f) continue;
        const auto it = std::find(faces.begin(), faces.end(), g);
        if (it != faces.end())
          parent[static_cast<size_t>(find(static_cast<int>(i)))] = find(static_cast<int>(it - faces.begin()));
      }
    }
  }
  int count = 0;
  for (size_t i = 0; i < faces.size(); ++i) {
    count += find(static_cast<int>(i)) == static_cast<int>(i);
    if (fan_of) fan_of->emplace_back(faces[i], find(static_cast<int>(i)));
  }
  return count;
}

// One cleaning round; returns true when any label changed.
bool clean_round(const Mesh& mesh, const MeshTopology& topo, const std::vector<bool>& avoid,
                 std::vector<int>& label, int min_faces, bool fill_pinches) {
  bool changed = false;
  const int nf = mesh.num_faces();
  const int nv = mesh.num_vertices();
  auto set = [&](int f, int l) {
    if (label[static_cast<size_t>(f)] != l) {
      label[static_cast<size_t>(f)] = l;
      changed = true;
    }
  };
  // 1. Each tooth keeps its largest component; tiny teeth vanish.
  std::vector<int> comp, sizes;
  std::map<int, std::vector<int>> by_label;  // label -> face list
  for (int f = 0; f < nf; ++f) {
    if (label[static_cast<size_t>(f)] != 0) by_label[label[static_cast<size_t>(f)]].push_back(f);
  }
  for (auto& [l, faces] : by_label) {
    const int lab = l;
    std::vector<int> c2, s2;
    label_components(
        topo, [&](int f) { return label[static_cast<size_t>(f)] == lab; }, c2, s2);
    const int best = static_cast<int>(std::max_element(s2.begin(), s2.end()) - s2.begin());
    const bool too_small = s2[static_cast<size_t>(best)] < min_faces;
    for (int f : faces) {
      if (too_small || c2[static_cast<size_t>(f)] != best) set(f, 0);
    }
  }
  // 2. Gum islands enclosed by a single tooth join that tooth.
  const int ng = label_components(
      topo, [&](int f) { return label[static_cast<size_t>(f)] == 0; }, comp, sizes);
  if (ng > 1) {
    const int main_gum = static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    std::vector<std::set<int>> touching(static_cast<size_t>(ng));
    std::vector<bool> on_border(static_cast<size_t>(ng), false);
    for (int f = 0; f < nf; ++f) {
      const int c = comp[static_cast<size_t>(f)];
      if (c < 0 || c == main_gum) continue;
      for (int k = 0; k < 3; ++k) {
        const auto ef = topo.edge_faces(topo.face_edge(f, k));
        if (ef.size() == 1) on_border[static_cast<size_t>(c)] = true;
        for (int g : ef) {
          if (label[static_cast<size_t>(g)] != 0)
            touching[static_cast<size_t>(c)].insert(label[static_cast<size_t>(g)]);
        }
      }
    }
    for (int f = 0; f < nf; ++f) {
      const int c = comp[static_cast<size_t>(f)];
      if (c < 0 || c == main_gum) continue;
      if (touching[static_cast<size_t>(c)].size() == 1 && !on_border[static_cast<size_t>(c)]) {
        set(f, *touching[static_cast<size_t>(c)].begin());
      }
    }
  }
  // 3. Vertices touching two teeth or the scan border hand their tooth faces to the gum;
  // 4. a tooth pinched at a vertex (several fans) takes all faces of that vertex.
  for (int v = 0; v < nv; ++v) {
    const auto vf = topo.vertex_faces(v);
    int first = 0;
    bool two_teeth = false, has_gum = false;
    for (int f : vf) {
      const int l = label[static_cast<size_t>(f)];
      if (l == 0) {
        has_gum = true;
      } else if (first == 0) {
        first = l;
      } else if (l != first) {
        two_teeth = true;
      }
    }
    if (first == 0) continue;
    if (two_teeth || avoid[static_cast<size_t>(v)]) {
      for (int f : vf) set(f, 0);
      continue;
    }
    std::vector<std::pair<int, int>> fan_of;
    if (has_gum && fan_count(mesh, topo, label, v, first, &fan_of) > 1) {
      if (fill_pinches) {
        for (int f : vf) set(f, first);
      } else {  // keep the largest fan only (always converges: the tooth only shrinks)
        std::map<int, int> size;
        for (const auto& [f, r] : fan_of) ++size[r];
        int best = -1, best_size = -1;
        for (const auto& [r, n] : size) {
          if (n > best_size) best = r, best_size = n;
        }
        for (const auto& [f, r] : fan_of) {
          if (r != best) set(f, 0);
        }
      }
    }
  }
  return changed;
}

}  // namespace

std::vector<int> face_labels_from_vertex_labels(const Mesh& mesh, const std::vector<int>& vertex_labels) {
  if (vertex_labels.size() != mesh.positions.size()) {
    throw InvalidInput(fmt::format("tooth extraction: {} vertex labels given for a mesh of {} vertices",
                                   vertex_labels.size(), mesh.positions.size()));
  }
  std::vector<int> out(mesh.faces.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& fv = mesh.faces[f];
    const int a = vertex_labels[static_cast<size_t>(fv[0])];
    const int b = vertex_labels[static_cast<size_t>(fv[1])];
    const int c = vertex_labels[static_cast<size_t>(fv[2])];
    if (a != 0 && (a == b || a == c)) {
      out[f] = a;
    } else if (b != 0 && b == c) {
      out[f] = b;
    }
  }
  return out;
}

ArchParts extract_parts_from_face_labels(const Mesh& mesh, std::vector<int> face_labels,
                                         const ExtractionOptions& options) {
  if (face_labels.size() != mesh.faces.size()) {
    throw InvalidInput(fmt::format("tooth extraction: {} face labels given for a mesh of {} faces",
                                   face_labels.size(), mesh.faces.size()));
  }
  const MeshTopology topo(mesh);
  std::set<int> given(face_labels.begin(), face_labels.end());
  given.erase(0);
  // Vertices no tooth may touch: the scan border and non-manifold vertices of the scan.
  std::vector<bool> avoid(mesh.positions.size(), false);
  {
    const std::vector<int> all(mesh.faces.size(), 1);
    for (int e = 0; e < topo.num_edges(); ++e) {
      if (topo.edge_faces(e).size() != 2) {
        for (int v : topo.edge_vertices(e)) avoid[static_cast<size_t>(v)] = true;
      }
    }
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (!avoid[static_cast<size_t>(v)] && fan_count(mesh, topo, all, v, 1) > 1)
        avoid[static_cast<size_t>(v)] = true;
    }
  }
  for (int round = 0; round < options.max_cleanup_rounds; ++round) {
    // First rounds fill pinches (grow the tooth); later rounds cut them (shrink), which always ends.
    const bool fill = round < options.max_cleanup_rounds / 2;
    if (!clean_round(mesh, topo, avoid, face_labels, options.min_tooth_faces, fill)) break;
  }
  ArchParts parts;
  parts.face_label = face_labels;
  std::set<int> present(face_labels.begin(), face_labels.end());
  present.erase(0);
  for (int l : given) {
    if (!present.count(l)) parts.dropped.push_back(l);
  }
  if (present.empty()) throw InvalidInput("tooth extraction: no tooth is left after cleaning the labels");

  const size_t nv = mesh.positions.size();
  parts.vertex_tooth.assign(nv, -1);
  parts.is_margin.assign(nv, false);
  std::map<int, int> tooth_index;
  for (int l : present) {
    tooth_index[l] = static_cast<int>(parts.teeth.size());
    parts.teeth.push_back(ToothPart{.fdi = l, .crown = {}, .vertex_map = {}, .margin = {}});
  }
  // Sub-meshes: crowns and gum with local indices.
  std::vector<int> gum_local(nv, -1);
  std::vector<std::vector<int>> crown_local(parts.teeth.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const int l = face_labels[f];
    const auto& fv = mesh.faces[f];
    if (l == 0) {
      Face nf{};
      for (int k = 0; k < 3; ++k) {
        const int v = fv[static_cast<size_t>(k)];
        int& li = gum_local[static_cast<size_t>(v)];
        if (li < 0) {
          li = static_cast<int>(parts.gum_vertex_map.size());
          parts.gum_vertex_map.push_back(v);
          parts.gum.positions.push_back(mesh.positions[static_cast<size_t>(v)]);
        }
        nf[static_cast<size_t>(k)] = li;
      }
      parts.gum.faces.push_back(nf);
    } else {
      const int t = tooth_index[l];
      ToothPart& tooth = parts.teeth[static_cast<size_t>(t)];
      auto& cl = crown_local[static_cast<size_t>(t)];
      if (cl.empty()) cl.assign(nv, -1);
      Face nf{};
      for (int k = 0; k < 3; ++k) {
        const int v = fv[static_cast<size_t>(k)];
        parts.vertex_tooth[static_cast<size_t>(v)] = t;
        int& li = cl[static_cast<size_t>(v)];
        if (li < 0) {
          li = static_cast<int>(tooth.vertex_map.size());
          tooth.vertex_map.push_back(v);
          tooth.crown.positions.push_back(mesh.positions[static_cast<size_t>(v)]);
        }
        nf[static_cast<size_t>(k)] = li;
      }
      tooth.crown.faces.push_back(nf);
    }
  }
  for (size_t v = 0; v < nv; ++v) {
    parts.is_margin[v] = parts.vertex_tooth[v] >= 0 && gum_local[v] >= 0;
  }
  for (auto& tooth : parts.teeth) {
    const MeshTopology ct(tooth.crown);
    const auto loops = boundary_loops(tooth.crown, ct);
    if (loops.size() != 1) {
      std::string sizes;
      for (const auto& loop : loops) {
        int at_scan_border = 0;
        for (int lv : loop)
          at_scan_border += topo.is_boundary_vertex(tooth.vertex_map[static_cast<size_t>(lv)]);
        sizes += fmt::format(" {} vertices ({} on the scan border);", loop.size(), at_scan_border);
      }
      throw TopologyError(fmt::format(
          "tooth extraction: tooth {} has {} boundary loops after cleaning, one gingival margin expected:{} "
          "the scan probably has a hole or a non-manifold vertex in this crown (repair it first)",
          tooth.fdi, loops.size(), sizes));
    }
    for (int lv : loops[0]) tooth.margin.push_back(tooth.vertex_map[static_cast<size_t>(lv)]);
  }
  return parts;
}

ArchParts extract_parts(const Mesh& mesh, const std::vector<int>& vertex_labels,
                        const ExtractionOptions& options) {
  return extract_parts_from_face_labels(mesh, face_labels_from_vertex_labels(mesh, vertex_labels), options);
}

}  // namespace orthoset
