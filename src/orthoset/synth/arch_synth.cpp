#include "orthoset/synth/arch_synth.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/synth/arch_field.hpp"
#include "orthoset/synth/class_lines.hpp"
#include "orthoset/synth/implicit_mesher.hpp"

namespace orthoset {
namespace {

bool in_jaw(Jaw jaw, int fdi) {
  const int q = fdi / 10;
  return jaw == Jaw::kUpper ? (q == 1 || q == 2) : (q == 3 || q == 4);
}

ArchLayoutOptions layout_options(Jaw jaw, const SynthOptions& o) {
  ArchLayoutOptions lo;
  lo.jaw = jaw;
  lo.form = o.form;
  lo.intermolar_width = o.intermolar_width;
  lo.tooth_scale = o.tooth_scale;
  lo.teeth_per_quadrant = o.teeth_per_quadrant;
  lo.curve_of_spee = o.curve_of_spee;
  lo.seed = o.seed;
  lo.malocclusion = o.malocclusion;
  auto keep = [&](std::vector<int>& v) { std::erase_if(v, [&](int f) { return !in_jaw(jaw, f); }); };
  keep(lo.malocclusion.missing);
  keep(lo.malocclusion.ectopic);
  std::erase_if(lo.malocclusion.adjust, [&](const auto& kv) { return !in_jaw(jaw, kv.first); });
  return lo;
}

ArchFieldOptions field_options(const SynthOptions& o) {
  ArchFieldOptions fo;
  fo.base_depth = o.base_depth > 0 ? o.base_depth : (o.closed ? 10.0 : 7.0);
  fo.noise = o.noise;
  fo.seed = o.seed;
  return fo;
}

// Drops the vertices no face uses, keeping the order of the others.
void drop_unused_vertices(Mesh& mesh) {
  std::vector<int> remap(mesh.positions.size(), -1);
  for (const Face& f : mesh.faces) {
    for (int v : f) remap[static_cast<size_t>(v)] = 0;
  }
  std::vector<Vec3> kept;
  for (size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] == 0) {
      remap[v] = static_cast<int>(kept.size());
      kept.push_back(mesh.positions[v]);
    }
  }
  for (Face& f : mesh.faces) {
    for (int& v : f) v = remap[static_cast<size_t>(v)];
  }
  mesh.positions = std::move(kept);
}

// Keeps the largest connected piece: the level set can also hold tiny closed bubbles (voids inside the
// solid where the blended fields leave a pocket), which no scan has.
void keep_largest_component(Mesh& mesh) {
  const Components c = connected_components(MeshTopology(mesh));
  if (c.count <= 1) return;
  std::vector<Face> kept;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (c.face_component[f] == 0) kept.push_back(mesh.faces[f]);
  }
  mesh.faces = std::move(kept);
  drop_unused_vertices(mesh);
}

// Removes the faces of the flat base (open option) and the vertices no face uses, keeping the order.
void remove_base(Mesh& mesh, double base_z, double voxel) {
  std::erase_if(mesh.faces, [&](const Face& f) {
    const Vec3& a = mesh.positions[static_cast<size_t>(f[0])];
    const Vec3& b = mesh.positions[static_cast<size_t>(f[1])];
    const Vec3& c = mesh.positions[static_cast<size_t>(f[2])];
    const double limit = base_z + 0.5 * voxel;
    if (a.z() > limit || b.z() > limit || c.z() > limit) return false;
    const Vec3 n = (b - a).cross(c - a);
    return n.z() < -0.9 * n.norm();
  });
  // Where the rim of the removed base touches itself, a vertex joins two boundary fans (a pinch):
  // remove the faces around such vertices until every boundary vertex has exactly two boundary edges.
  for (int round = 0; round < 20; ++round) {
    const MeshTopology topo(mesh);
    std::vector<int> boundary_edges(mesh.positions.size(), 0);
    for (int e = 0; e < topo.num_edges(); ++e) {
      if (topo.edge_faces(e).size() != 1) continue;
      for (int v : topo.edge_vertices(e)) ++boundary_edges[static_cast<size_t>(v)];
    }
    const size_t before = mesh.faces.size();
    std::erase_if(mesh.faces, [&](const Face& f) {
      return boundary_edges[static_cast<size_t>(f[0])] > 2 || boundary_edges[static_cast<size_t>(f[1])] > 2 ||
             boundary_edges[static_cast<size_t>(f[2])] > 2;
    });
    if (mesh.faces.size() == before) break;
  }
  drop_unused_vertices(mesh);
  keep_largest_component(mesh);
}

// Makes every label one connected region: each component that is not the largest of its label is merged
// whole into the neighbouring component it shares most edges with (preferring components that are the
// largest of their label, then larger ones), until every label has one component. Each round merges
// every stray component into a larger or final one, so the count of components falls and the loop ends.
void make_labels_connected(const Mesh& mesh, std::vector<int>& labels) {
  const MeshTopology topo(mesh);
  const int n = mesh.num_vertices();
  std::vector<int> comp(static_cast<size_t>(n));
  std::vector<int> stack;
  for (int round = 0; round < 100; ++round) {
    std::fill(comp.begin(), comp.end(), -1);
    std::vector<int> comp_label, comp_size;
    for (int v = 0; v < n; ++v) {
      if (comp[static_cast<size_t>(v)] >= 0) continue;
      const int id = static_cast<int>(comp_size.size());
      const int lab = labels[static_cast<size_t>(v)];
      comp_label.push_back(lab);
      comp_size.push_back(0);
      stack.assign(1, v);
      comp[static_cast<size_t>(v)] = id;
      while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        ++comp_size[static_cast<size_t>(id)];
        for (int w : topo.vertex_neighbors(u)) {
          if (comp[static_cast<size_t>(w)] < 0 && labels[static_cast<size_t>(w)] == lab) {
            comp[static_cast<size_t>(w)] = id;
            stack.push_back(w);
          }
        }
      }
    }
    std::map<int, int> largest;  // label -> its largest component
    for (size_t c = 0; c < comp_size.size(); ++c) {
      auto it = largest.find(comp_label[c]);
      if (it == largest.end() || comp_size[c] > comp_size[static_cast<size_t>(it->second)]) {
        largest[comp_label[c]] = static_cast<int>(c);
      }
    }
    auto is_final = [&](int c) { return largest[comp_label[static_cast<size_t>(c)]] == c; };
    // Contacts of each stray component with its neighbouring components.
    std::map<int, std::map<int, int>> contacts;
    for (int v = 0; v < n; ++v) {
      const int c = comp[static_cast<size_t>(v)];
      if (is_final(c)) continue;
      for (int w : topo.vertex_neighbors(v)) {
        const int d = comp[static_cast<size_t>(w)];
        if (d != c) ++contacts[c][d];
      }
    }
    if (contacts.empty()) return;
    auto rank = [&](int c) { return std::tuple(is_final(c) ? 1 : 0, comp_size[static_cast<size_t>(c)], -c); };
    std::map<int, int> new_label;
    for (const auto& [c, neighbours] : contacts) {
      int best = -1;
      for (const auto& [d, count] : neighbours) {
        if (rank(d) <= rank(c)) continue;  // merge only into a final or a larger component
        if (best < 0 || std::tuple(is_final(d) ? 1 : 0, count, rank(d)) >
                            std::tuple(is_final(best) ? 1 : 0, neighbours.at(best), rank(best))) {
          best = d;
        }
      }
      if (best >= 0) new_label[c] = comp_label[static_cast<size_t>(best)];
    }
    for (int v = 0; v < n; ++v) {
      auto it = new_label.find(comp[static_cast<size_t>(v)]);
      if (it != new_label.end()) labels[static_cast<size_t>(v)] = it->second;
    }
  }
}

struct Meshed {
  Mesh mesh;
  double voxel;
};

Meshed mesh_arch(const ArchField& field, const SynthOptions& o, double progress_lo, double progress_hi) {
  auto sub = [&](double a, double b) -> ProgressCallback {
    if (!o.progress) return {};
    return [&o, a, b](double f, std::string_view stage) { o.progress(a + (b - a) * f, stage); };
  };
  ImplicitMeshOptions mo;
  mo.bounds = field.bounds();
  auto fn = [&field](const Vec3& p) { return field(p); };
  // Coarse pass to measure how the vertex count scales, then the pass at the target resolution
  // (a level-set mesh has about area / voxel^2 vertices).
  const double guess = std::sqrt(6000.0 / o.target_vertices);
  mo.voxel_size = std::clamp(4.0 * guess, 0.5, 1.5);
  mo.progress = sub(progress_lo, progress_lo + 0.15 * (progress_hi - progress_lo));
  Mesh coarse = mesh_implicit(fn, mo);
  if (!o.closed) remove_base(coarse, field.base_z(), mo.voxel_size);  // count only what is kept
  const double voxel =
      mo.voxel_size * std::sqrt(static_cast<double>(coarse.num_vertices()) / o.target_vertices);
  mo.voxel_size = voxel;
  mo.progress = sub(progress_lo + 0.15 * (progress_hi - progress_lo), progress_hi);
  Meshed m{mesh_implicit(fn, mo), voxel};
  keep_largest_component(m.mesh);
  if (!o.closed) remove_base(m.mesh, field.base_z(), voxel);
  return m;
}

// The labels are exact at mesh resolution (docs/synth.md, "Labels"): the marching-cubes mesh is split
// along the groove's deepest line (crown field = gum field; those vertices are gingiva, as in the labels of
// 146 of the 157 real scans), its vertices put on the surface there, the mesh around the lines relaxed,
// and the vertices near a contact line between two crowns (their fields equal) moved off it, so that every
// vertex lies clearly on one side of it.
constexpr int kRelaxRings = 3;             // vertex rings around the lines that are relaxed
constexpr int kRelaxSweeps = 3;            // Gauss-Seidel sweeps of the relaxation
constexpr double kContactClearance = 0.3;  // share of an edge a vertex keeps from a contact line

Vec3 numeric_gradient(const std::function<double(const Vec3&)>& f, const Vec3& p) {
  constexpr double h = 1e-4;  // mm
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 e = Vec3::Zero();
    e[i] = h;
    g[i] = (f(p + e) - f(p - e)) / (2 * h);
  }
  return g;
}

// The point near x on the surface where side(., a, b) = value: alternately along the field's gradient and
// the side function's gradient in the tangent plane (Newton steps).
Vec3 surface_point_at(const ArchField& field, const ClassSide& side, Vec3 p, int a, int b, double value) {
  const std::function<double(const Vec3&)> surface = [&field](const Vec3& x) { return field(x); };
  const std::function<double(const Vec3&)> line = [&side, a, b](const Vec3& x) { return side(x, a, b); };
  for (int it = 0; it < 4; ++it) {
    const Vec3 gf = numeric_gradient(surface, p);
    if (gf.squaredNorm() < 1e-12) break;
    p -= surface(p) * gf / gf.squaredNorm();
    const Vec3 n = gf.normalized();
    Vec3 gl = numeric_gradient(line, p);
    gl -= gl.dot(n) * n;
    if (gl.squaredNorm() < 1e-12) break;
    p -= (line(p) - value) * gl / gl.squaredNorm();
  }
  const Vec3 gf = numeric_gradient(surface, p);
  if (gf.squaredNorm() > 1e-12) p -= surface(p) * gf / gf.squaredNorm();
  return p;
}

// Moves the line vertices a pass made (on the mesh's straight edges) onto the surface itself and onto the
// line there.
void place_on_lines(Mesh& mesh, const ArchField& field, const ClassLines& lines, const ClassSide& side,
                    double max_move) {
  tbb::parallel_for(size_t{0}, lines.vertices.size(), [&](size_t k) {
    Vec3& x = mesh.positions[static_cast<size_t>(lines.vertices[k])];
    const Vec3 p = surface_point_at(field, side, x, lines.classes[k][0], lines.classes[k][1], 0.0);
    if ((p - x).norm() < max_move) x = p;
  });
}

// Relaxes the vertices within kRelaxRings of the gum line and of the contacts between crowns (a smoother
// mesh where the labels change: the marching-cubes mesh has slivers in those creases). Line vertices slide
// along their line; the others keep their side of it.
void relax_around_lines(Mesh& mesh, const ArchField& field, const std::vector<int>& cls,
                        const ClassLines& gum_line, const ClassSide& gum_side) {
  const MeshTopology topo(mesh);
  const size_t n = mesh.positions.size();
  std::vector<int> tooth(n, -1), front = gum_line.vertices, line_of(n, -1);
  tbb::parallel_for(size_t{0}, n, [&](size_t v) {
    if (cls[v] == 1) tooth[v] = field.parts(mesh.positions[v]).tooth;
  });
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const int t = tooth[static_cast<size_t>(v)];
    for (int w : topo.vertex_neighbors(v)) {
      const int tw = tooth[static_cast<size_t>(w)];
      if (t >= 0 && tw >= 0 && t != tw) {
        front.push_back(v);
        break;
      }
    }
  }
  std::vector<char> movable(n, 0);
  for (int v : front) movable[static_cast<size_t>(v)] = 1;
  for (int r = 0; r < kRelaxRings; ++r) {
    std::vector<int> next;
    for (int v : front)
      for (int w : topo.vertex_neighbors(v))
        if (!movable[static_cast<size_t>(w)]) movable[static_cast<size_t>(w)] = 1, next.push_back(w);
    front.swap(next);
  }
  for (size_t k = 0; k < gum_line.vertices.size(); ++k)
    line_of[static_cast<size_t>(gum_line.vertices[k])] = static_cast<int>(k);
  const auto to_surface = [&](int v, const Vec3& x) {
    const int k = line_of[static_cast<size_t>(v)];
    if (k < 0) return surface_point_at(field, gum_side, x, 0, 1, gum_side(x, 0, 1));
    const auto [a, b] = gum_line.classes[static_cast<size_t>(k)];
    return surface_point_at(field, gum_side, x, a, b, 0.0);
  };
  const auto keeps = [&](int v, const Vec3& x) {
    const int c = cls[static_cast<size_t>(v)];
    return c < 0 || (gum_side(x, 0, 1) > 0) == (c == 1);
  };
  relax_vertices(mesh, movable, to_surface, keeps, kRelaxSweeps);
}

std::vector<int> align_and_label(Mesh& mesh, const ArchField& field, double voxel) {
  const auto& teeth = field.layout().teeth;
  // Pass 1: gum (class 0) against the crowns (class 1), split along the deepest line.
  std::vector<int> cls(mesh.positions.size());
  tbb::parallel_for(size_t{0}, mesh.positions.size(), [&](size_t v) {
    const ArchField::Parts p = field.parts(mesh.positions[v]);
    cls[v] = p.tooth >= 0 && p.tooth_distance < p.gum_distance ? 1 : 0;
  });
  const ClassSide gum_side = [&field](const Vec3& x, int a, int) {
    const ArchField::Parts p = field.parts(x);
    const double d = p.tooth >= 0 ? p.gum_distance - p.tooth_distance : p.gum_distance - 1e9;
    return a == 0 ? d : -d;
  };
  const ClassLines gum_line = split_along_class_lines(mesh, cls, gum_side);
  place_on_lines(mesh, field, gum_line, gum_side, 0.5 * voxel);
  relax_around_lines(mesh, field, cls, gum_line, gum_side);
  // Pass 2: between the crowns (class = the nearest crown), vertices moved off the contact lines.
  std::vector<int> tooth(mesh.positions.size(), -1);
  tbb::parallel_for(size_t{0}, mesh.positions.size(), [&](size_t v) {
    if (cls[v] == 1) tooth[v] = field.parts(mesh.positions[v]).tooth;
  });
  const ClassSide contact_side = [&field](const Vec3& x, int a, int b) {
    return field.crown(x, a) - field.crown(x, b);
  };
  const ClassRelocate relocate = [&field, &contact_side](const Vec3& x, int a, int b, double value) {
    return surface_point_at(field, contact_side, x, a, b, value);
  };
  ClassLineOptions clearance;
  clearance.snap = kContactClearance;
  move_off_class_lines(mesh, tooth, contact_side, relocate, 0.5 * voxel, clearance);
  std::vector<int> labels(mesh.positions.size(), 0);
  tbb::parallel_for(size_t{0}, labels.size(), [&](size_t v) {
    if (cls[v] != 1) return;                                    // gum, or on the gum line
    const ArchField::Parts p = field.parts(mesh.positions[v]);  // moved vertices
    if (p.tooth >= 0 && p.tooth_distance < p.gum_distance)
      labels[v] = teeth[static_cast<size_t>(p.tooth)].fdi;
  });
  make_labels_connected(mesh, labels);
  return labels;
}

SynthArch finish(Jaw jaw, const SynthOptions& o, ArchLayout layout, const ArchField& field, Meshed meshed) {
  SynthArch a;
  a.labels.id_patient = fmt::format("synth-{}", o.seed);
  a.labels.jaw = jaw;
  a.labels.labels = align_and_label(meshed.mesh, field, meshed.voxel);
  for (const ToothPlacement& t : layout.teeth) {
    if (std::find(a.labels.labels.begin(), a.labels.labels.end(), t.fdi) == a.labels.labels.end()) {
      throw InvalidInput(
          fmt::format("synth: tooth {} is buried in the gum and has no surface at a voxel size "
                      "of {:.2f} mm; ask for more vertices or a smaller displacement",
                      t.fdi, meshed.voxel));
    }
  }
  a.mesh = std::move(meshed.mesh);
  a.voxel_size = meshed.voxel;
  a.layout = std::move(layout);
  return a;
}

void check_options(const SynthOptions& o) {
  if (o.target_vertices < 1000 || o.target_vertices > 1000000) {
    throw InvalidInput(fmt::format("synth: {} target vertices; use 1000 .. 1000000 (10k .. 300k is typical)",
                                   o.target_vertices));
  }
  if (o.noise < 0 || o.noise > 0.5) throw InvalidInput("synth: noise must be within 0 .. 0.5 mm");
  if (o.base_depth < 0 || o.base_depth > 40)
    throw InvalidInput("synth: base depth must be within 0 .. 40 mm");
}

Vec3 incisal_edge(const ToothPlacement& t) {
  return t.origin + t.axes.col(2) * t.shape.height;
}

}  // namespace

SynthArch synthesize_arch(Jaw jaw, const SynthOptions& o) {
  check_options(o);
  // A single arch: a tooth of the other jaw in a list is a mistake, not something to skip.
  auto check_jaw = [&](int fdi, const char* what) {
    if (!in_jaw(jaw, fdi) && fdi / 10 >= 1 && fdi / 10 <= 4) {
      throw InvalidInput(fmt::format("synth: {} names tooth {}, a {} tooth, for an {} arch", what, fdi,
                                     jaw == Jaw::kUpper ? "lower" : "upper",
                                     jaw == Jaw::kUpper ? "upper" : "lower"));
    }
  };
  for (int f : o.malocclusion.missing) check_jaw(f, "--missing");
  for (int f : o.malocclusion.ectopic) check_jaw(f, "--ectopic");
  for (const auto& [f, adj] : o.malocclusion.adjust) check_jaw(f, "a per-tooth adjustment");
  report(o.progress, 0.0, "layout");
  ArchLayout layout = make_arch_layout(layout_options(jaw, o));
  const ArchField field(layout, field_options(o));
  Meshed meshed = mesh_arch(field, o, 0.0, 0.9);
  report(o.progress, 0.9, "labels");
  SynthArch a = finish(jaw, o, layout, field, std::move(meshed));
  report(o.progress, 1.0, "done");
  return a;
}

SynthOcclusion synthesize_occlusion(const SynthOptions& o) {
  check_options(o);
  report(o.progress, 0.0, "layout");
  ArchLayout lower_layout = make_arch_layout(layout_options(Jaw::kLower, o));
  ArchLayout upper_layout = make_arch_layout(layout_options(Jaw::kUpper, o));
  const ArchFieldOptions fo = field_options(o);
  const ArchField lower_field(lower_layout, fo);
  ArchFieldOptions fo_upper = fo;
  fo_upper.seed = o.seed + 1000003;
  const ArchField upper_field(upper_layout, fo_upper);

  Meshed lower = mesh_arch(lower_field, o, 0.0, 0.4);
  // Upper frame -> common frame: p = R q + t, R = 180 degrees about y.
  const Eigen::Matrix3d rot = Eigen::Vector3d(-1, 1, -1).asDiagonal();
  auto molar = [](const ArchLayout& l) {
    double s = 0, w = 0;
    for (const auto& t : l.teeth) {
      if (t.position == 6) s = std::abs(t.s), w = t.width;
    }
    return std::pair{l.curve.point(s).y(), w};
  };
  const auto [ly, lw] = molar(lower_layout);
  const auto [uy, uw] = molar(upper_layout);
  // Class I: the upper first molar's mesio-buccal cusp (about 0.47 of its half-width mesial of its centre)
  // over the lower first molar's buccal groove (about 0.26 of the lower half-width mesial): the upper
  // molar's centre about 0.1 of its width distal to the lower one's.
  Vec3 trans(0, ly - uy - (0.235 * uw - 0.13 * lw), 0);
  // Lower crown vertices near the occlusal plane are the probes of the gap between the arches.
  std::vector<Vec3> probes;
  for (const Vec3& p : lower.mesh.positions) {
    if (p.z() > -4.0) probes.push_back(p);
  }
  auto gap = [&](double tz) {
    const Vec3 t(trans.x(), trans.y(), tz);
    double g = 1e9;
    for (const Vec3& p : probes) g = std::min(g, upper_field(rot.transpose() * (p - t)));
    return g;
  };
  // Lower the upper arch until the closest crown-to-crown gap is 0.05 mm (gap grows with tz).
  double lo = -6.0, hi = 8.0;
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (gap(mid) > 0.05 ? hi : lo) = mid;
  }
  trans.z() = hi;
  report(o.progress, 0.45, "meshing");
  Meshed upper = mesh_arch(upper_field, o, 0.45, 0.9);
  report(o.progress, 0.9, "labels");
  // Labels (and the lines they are aligned to) come from the upper field in its own frame; then the mesh
  // is moved into the common frame (the rotation has det +1, so orientation is kept).
  SynthOcclusion r;
  r.upper = finish(Jaw::kUpper, o, upper_layout, upper_field, std::move(upper));
  for (Vec3& p : r.upper.mesh.positions) p = rot * p + trans;
  r.upper.rotation = rot;
  r.upper.translation = trans;
  r.lower = finish(Jaw::kLower, o, lower_layout, lower_field, std::move(lower));
  r.molar_gap = gap(trans.z());
  // Incisor relation from the central incisors' edges.
  Vec3 ue = Vec3::Zero(), le = Vec3::Zero();
  int nu = 0, nl = 0;
  for (const auto& t : r.upper.layout.teeth) {
    if (t.position == 1) ue += rot * incisal_edge(t) + trans, ++nu;
  }
  for (const auto& t : r.lower.layout.teeth) {
    if (t.position == 1) le += incisal_edge(t), ++nl;
  }
  if (nu && nl) {
    ue /= nu;
    le /= nl;
    r.overjet = ue.y() - le.y();
    r.overbite = le.z() - ue.z();
  }
  report(o.progress, 1.0, "done");
  return r;
}

std::string tooth_poses_json(const std::vector<const SynthArch*>& arches, const SynthOptions& o,
                             const SynthOcclusion* occlusion) {
  using nlohmann::ordered_json;
  auto vec = [](const Vec3& v) {
    return ordered_json::array(
        {std::round(v.x() * 1e4) / 1e4, std::round(v.y() * 1e4) / 1e4, std::round(v.z() * 1e4) / 1e4});
  };
  ordered_json j;
  j["generator"] = "orthoset synth";
  j["seed"] = o.seed;
  j["units"] = "mm, degrees";
  j["conventions"] = {
      {"centre", "crown centre: on the long axis, half the crown height above the cervical line"},
      {"cervical", "centre of the cervical line (cemento-enamel junction) on the long axis"},
      {"occlusal_axis", "unit vector root -> crown along the long axis"},
      {"mesial_axis", "unit vector distal -> mesial, along the arch towards the midline"},
      {"buccal_axis", "unit vector lingual -> buccal (labial)"},
      {"handedness",
       "left and right teeth are mirror images: their (mesial, buccal, occlusal) frames have "
       "opposite handedness"},
      {"deviation",
       "malocclusion applied relative to the ideal pose: rotation about the long axis (+ mesial "
       "surface buccally), tip (+ crown mesially), torque (+ crown buccally), shift (mesial, "
       "buccal, occlusal) mm"}};
  ordered_json jaws = ordered_json::object();
  for (const SynthArch* a : arches) {
    ordered_json teeth = ordered_json::object();
    for (const ToothPlacement& t : a->layout.teeth) {
      ordered_json tj;
      tj["type"] = std::string(tooth_type_name(t.position));
      tj["centre"] = vec(a->rotation * t.centre() + a->translation);
      tj["cervical"] = vec(a->rotation * t.origin + a->translation);
      tj["occlusal_axis"] = vec(a->rotation * t.axes.col(2));
      tj["mesial_axis"] = vec(a->rotation * t.axes.col(0));
      tj["buccal_axis"] = vec(a->rotation * t.axes.col(1));
      tj["mesiodistal_width"] = std::round(t.width * 1e4) / 1e4;
      tj["crown_height"] = std::round(t.shape.height * 1e4) / 1e4;
      tj["deviation"] = {{"rotation", std::round(t.applied.rotation * 1e3) / 1e3},
                         {"tip", std::round(t.applied.tip * 1e3) / 1e3},
                         {"torque", std::round(t.applied.torque * 1e3) / 1e3},
                         {"shift", vec(t.applied.shift)}};
      teeth[std::to_string(t.fdi)] = tj;
    }
    ordered_json aj;
    aj["arch_form"] = std::string(arch_form_name(o.form));
    aj["vertices"] = a->mesh.num_vertices();
    aj["voxel_size"] = std::round(a->voxel_size * 1e5) / 1e5;
    aj["teeth"] = teeth;
    aj["missing"] = a->layout.missing;
    jaws[a->labels.jaw == Jaw::kUpper ? "upper" : "lower"] = aj;
  }
  j["frame"] = occlusion
                   ? "common occlusion frame: +z superior, +y anterior, +x patient's right; origin on the "
                     "lower arch's midline at its occlusal plane"
                   : "arch frame: +z occlusal (crowns up), +y anterior, origin on the midline at the "
                     "occlusal plane; upper arch: +x patient's left; lower arch: +x patient's right";
  j["jaws"] = jaws;
  if (occlusion) {
    j["occlusion"] = {{"overjet", std::round(occlusion->overjet * 1e3) / 1e3},
                      {"overbite", std::round(occlusion->overbite * 1e3) / 1e3},
                      {"closest_gap", std::round(occlusion->molar_gap * 1e3) / 1e3}};
  }
  return j.dump(2) + "\n";
}

}  // namespace orthoset
