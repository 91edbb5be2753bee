#include "orthoset/gum/rbf_morph.hpp"

#include <fmt/core.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"

namespace orthoset {
namespace {

// Keeps loop vertices at least `spacing` apart along the loop (the first is always kept).
void thin_loop(const Mesh& arch, const std::vector<int>& loop, double spacing, std::vector<int>& out) {
  if (loop.empty()) return;
  Vec3 last = arch.positions[static_cast<size_t>(loop[0])];
  out.push_back(loop[0]);
  for (size_t k = 1; k < loop.size(); ++k) {
    const Vec3& p = arch.positions[static_cast<size_t>(loop[k])];
    if ((p - last).norm() >= spacing) {
      out.push_back(loop[k]);
      last = p;
    }
  }
}

// Sparse rows of anchor coefficients (na x 4 nt, column block 4T..4T+3 for tooth T): per anchor only the
// teeth it carries noticeably (0.35 |c_xyz| + 3 |c_1| >= keep).
struct SparseRows {
  std::vector<int> offsets, tooth;
  std::vector<Eigen::Vector4d> w;
};
SparseRows sparse_rows(const Eigen::MatrixXd& w, int nt, double keep) {
  SparseRows r;
  r.offsets.assign(static_cast<size_t>(w.rows()) + 1, 0);
  for (Eigen::Index i = 0; i < w.rows(); ++i) {
    for (int t = 0; t < nt; ++t) {
      const Eigen::Vector4d c = w.block<1, 4>(i, 4 * t).transpose();
      if (0.35 * c.head<3>().norm() + 3.0 * std::abs(c[3]) >= keep) {
        r.tooth.push_back(t);
        r.w.push_back(c);
      }
    }
    r.offsets[static_cast<size_t>(i) + 1] = static_cast<int>(r.tooth.size());
  }
  return r;
}

// Adds phi(|p - a_j|) c_{j,T} of every anchor j within the support to g[4T..4T+3], and with `more` (rows of a
// second right-hand side, same anchors) its sum to g[4 (nt + T) ..] in the same pass.
void evaluate_rows(const detail::PointGrid& grid, const SparseRows& rows, const SparseRows* more, int nt,
                   const RbfMorphOptions& options, const Vec3& p, double* g) {
  auto add = [](const SparseRows& r, int j, double phi, double* out) {
    const auto b = static_cast<size_t>(r.offsets[static_cast<size_t>(j)]);
    const auto e = static_cast<size_t>(r.offsets[static_cast<size_t>(j) + 1]);
    for (size_t k = b; k < e; ++k) {
      double* gt = out + 4 * r.tooth[k];
      for (int c = 0; c < 4; ++c) gt[c] += phi * r.w[k][c];
    }
  };
  grid.for_each_within(p, [&](int j, double r) {
    const double phi = rbf_kernel(options.kernel, r, options.support_radius);
    add(rows, j, phi, g);
    if (more) add(*more, j, phi, g + 4 * nt);
  });
}

// mm; border_release_distance, at most the support (distances beyond it are not looked up).
double release_distance(const RbfMorphOptions& o) {
  return std::min(o.border_release_distance, o.support_radius);
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// The anchors of rbf_gum_weights and what the border release needs of them.
struct Anchors {
  const std::vector<int>& tooth;  // tooth of a margin anchor; -2 blend, -1 fixed border
  const std::vector<Vec3>& pos;   // relative to the morph's origin
  size_t num_tooth, num_moving;   // margin anchors first, then blend anchors, then the fixed border
  const std::vector<size_t>& blend_kept;
  const detail::PointGrid& margins;  // the margin anchors, radius support_radius
};

// Distance (mm) from p to each tooth's margin anchors, `cap` where farther: d[t] for tooth t, in one pass
// over the grid.
void margin_distances(const Anchors& a, const Vec3& p, double cap, std::vector<double>& d) {
  std::fill(d.begin(), d.end(), cap);
  a.margins.for_each_within(p, [&](int i, double r) {
    const int t = a.tooth[static_cast<size_t>(i)];
    if (t >= 0 && static_cast<size_t>(t) < d.size())
      d[static_cast<size_t>(t)] = std::min(d[static_cast<size_t>(t)], r);
  });
}

// The coefficients of every tooth's border release (none: empty rows): per tooth T, the fixed border anchors
// within D = border_release_distance of T's margin follow T by b_T = 1 - smoothstep(d_T / D), and T's border
// blend anchors (weight w, a straight fall over d_B + d_T = d_B / w to the border) fall to the followed
// border instead, w + (1 - w) b_T(d_B / w); every other anchor keeps its data. The same factorisation, one
// more solve. Coefficients are kept down to `keep` (mm of effect for a 3 mm / 20° motion): dropping one
// changes the release by one smooth kernel bump of at most that height, so the field stays smooth.
SparseRows release_rows(const Anchors& a, const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& solver,
                        const RbfMorphOptions& options, int nt, double keep) {
  const double d_release = release_distance(options);
  const auto na = static_cast<Eigen::Index>(a.pos.size());
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(na, 4 * nt);
  bool any = false;
  std::vector<double> dist(static_cast<size_t>(nt));
  for (auto i = static_cast<Eigen::Index>(a.num_moving); i < na; ++i) {
    const Vec3& p = a.pos[static_cast<size_t>(i)];
    margin_distances(a, p, d_release, dist);
    for (int t = 0; t < nt; ++t) {
      const double b = 1.0 - smoothstep(dist[static_cast<size_t>(t)] / d_release);
      if (!(b > 0.0)) continue;
      q.block<1, 3>(i, 4 * t) = b * p.transpose();
      q(i, 4 * t + 3) = b;
      any = true;
    }
  }
  if (!any) return {};  // no fixed border near a margin: nothing to release
  for (size_t k = 0; k < a.blend_kept.size(); ++k) {
    const BlendAnchor& b = options.blend_anchors[a.blend_kept[k]];
    const double w = b.weight[0];
    if (!(b.border_distance > 0.0) || b.tooth[0] < 0 || !(w > 0.0) || !(w < 1.0)) continue;
    const double dw = (1.0 - w) * (1.0 - smoothstep(b.border_distance / w / d_release));
    const auto i = static_cast<Eigen::Index>(a.num_tooth + k);
    q.block<1, 3>(i, 4 * b.tooth[0]) = dw * a.pos[static_cast<size_t>(i)].transpose();
    q(i, 4 * b.tooth[0] + 3) = dw;
  }
  const Eigen::MatrixXd c = solver.solve(q);
  if (solver.info() != Eigen::Success || !c.allFinite()) {
    throw Error("RBF gum morph: solving for the border release coefficients failed");
  }
  return sparse_rows(c, nt, keep);
}

// mm; the release on the free gum is dropped where its effect on a 3 mm / 20° motion is below this (a step of
// at most this much where it ends, far below a face; on the split close-cut bench arch 0.47 M entries instead
// of 1.53 M at the weights' 1e-5 mm, and the 384 close-cut moves stay 0 / 0: docs/gum.md, gum7).
constexpr double kReleaseTolerance = 1e-3;

// `w` holds the weights of teeth 0..nt-1 and, as teeth nt..2nt-1, their border release on the free gum: moves
// the release into w.release_* (per tooth: its border entries first, then the free gum's) and adds the border
// within D of each tooth's margin. A border vertex is fixed by the morph (its interpolant there is not used:
// between two border anchors it need not be 0); released, it takes the whole interpolant, the morph's part
// faded in by b_T = 1 - smoothstep(d_T / D) like its anchors' release, for the teeth within D only (the rest
// of the border stays fixed).
void split_release(const Mesh& arch, const ArchParts& parts, std::span<const char> flags,
                   const RbfMorphOptions& options, const Vec3& origin, const Anchors& anchors,
                   const detail::PointGrid& grid, const SparseRows& rows, const SparseRows& release,
                   GumWeights& w) {
  const int nt = static_cast<int>(parts.teeth.size());
  const double d_release = release_distance(options);
  std::vector<int> border;
  for (size_t v = 0; v < flags.size(); ++v) {
    if (flags[v] == 1 && parts.vertex_tooth[v] < 0 &&
        anchors.margins.any_within(arch.positions[v] - origin, d_release))
      border.push_back(static_cast<int>(v));
  }
  const std::vector<int> bv = border;
  const GumWeights on_border =
      gather_weights(origin, std::move(border), nt, options.weight_tolerance, [&](size_t i, double* g) {
        const Vec3 p = arch.positions[static_cast<size_t>(bv[i])] - origin;
        std::vector<double> both(8 * static_cast<size_t>(nt), 0.0), dist(static_cast<size_t>(nt));
        evaluate_rows(grid, rows, &release, nt, options, p, both.data());
        margin_distances(anchors, p, d_release, dist);
        for (int t = 0; t < nt; ++t) {
          const double b = 1.0 - smoothstep(dist[static_cast<size_t>(t)] / d_release);
          if (!(b > 0.0)) continue;
          for (int k = 4 * t; k < 4 * t + 4; ++k)
            g[k] = both[static_cast<size_t>(4 * nt + k)] + b * both[static_cast<size_t>(k)];
        }
      });
  // The release on the free gum is kept where its effect on a 3 mm / 20° motion reaches release_tolerance: it
  // spreads over the gum within the support, and an update that releases a tooth pays per entry.
  const double release_tolerance = std::max(options.weight_tolerance, kReleaseTolerance);
  auto effect = [](const std::array<float, 4>& g) {
    return 0.35 * std::sqrt(double{g[0]} * g[0] + double{g[1]} * g[1] + double{g[2]} * g[2]) +
           3.0 * std::abs(double{g[3]});
  };
  // Count per tooth, then fill: border entries first.
  std::vector<int> count(static_cast<size_t>(nt), 0);
  w.release_border_count.assign(static_cast<size_t>(nt), 0);
  for (int t : on_border.tooth) ++w.release_border_count[static_cast<size_t>(t)];
  for (size_t k = 0; k < w.tooth.size(); ++k)
    if (w.tooth[k] >= nt && effect(w.g[k]) >= release_tolerance)
      ++count[static_cast<size_t>(w.tooth[k] - nt)];
  w.release_offsets.assign(static_cast<size_t>(nt) + 1, 0);
  for (size_t t = 0; t < static_cast<size_t>(nt); ++t)
    w.release_offsets[t + 1] = w.release_offsets[t] + w.release_border_count[t] + count[t];
  w.release_vertex.assign(static_cast<size_t>(w.release_offsets.back()), -1);
  w.release_g.assign(w.release_vertex.size(), {});
  std::vector<int> next(w.release_offsets.begin(), w.release_offsets.end() - 1);
  auto put = [&](int t, int v, const std::array<float, 4>& g) {
    const auto slot = static_cast<size_t>(next[static_cast<size_t>(t)]++);
    w.release_vertex[slot] = v;
    w.release_g[slot] = g;
  };
  for (size_t i = 0; i < on_border.vertex.size(); ++i) {
    for (int k = on_border.offsets[i]; k < on_border.offsets[i + 1]; ++k)
      put(on_border.tooth[static_cast<size_t>(k)], on_border.vertex[i], on_border.g[static_cast<size_t>(k)]);
  }
  // The free gum's release out of w, in place.
  size_t kept = 0;
  for (size_t i = 0; i < w.vertex.size(); ++i) {
    const auto b = static_cast<size_t>(w.offsets[i]), e = static_cast<size_t>(w.offsets[i + 1]);
    w.offsets[i] = static_cast<int>(kept);
    for (size_t k = b; k < e; ++k) {
      if (w.tooth[k] >= nt) {
        if (effect(w.g[k]) >= release_tolerance) put(w.tooth[k] - nt, w.vertex[i], w.g[k]);
        continue;
      }
      w.tooth[kept] = w.tooth[k];
      w.g[kept++] = w.g[k];
    }
  }
  w.offsets.back() = static_cast<int>(kept);
  w.tooth.resize(kept);
  w.g.resize(kept);
}

}  // namespace

double rbf_kernel(RbfKernel kernel, double r, double h) noexcept {
  const double s = r / h;
  if (s >= 1.0) return 0.0;
  const double a = 1.0 - s;
  switch (kernel) {
    case RbfKernel::kWendlandC2: {
      const double a2 = a * a;
      return a2 * a2 * (4.0 * s + 1.0);
    }
    case RbfKernel::kWendlandC4: {
      const double a3 = a * a * a;
      return a3 * a3 * (35.0 * s * s + 18.0 * s + 3.0) / 3.0;
    }
  }
  return 0.0;
}

GumWeights rbf_gum_weights(const Mesh& arch, const ArchParts& parts, const RbfMorphOptions& options) {
  if (parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput("RBF gum morph: the segmentation does not belong to this arch (vertex counts differ)");
  }
  if (!(options.support_radius > 0.0) || !(options.anchor_spacing >= 0.0) ||
      !(options.border_follow_distance >= 0.0) || !(options.border_release_distance >= 0.0)) {
    throw InvalidInput(
        "RBF gum morph: support_radius must be > 0 mm, anchor_spacing, border_follow_distance and "
        "border_release_distance >= 0 mm");
  }
  const double h = options.support_radius;
  const Vec3 origin = bounding_box(arch).center();
  const int nt = static_cast<int>(parts.teeth.size());
  report(options.progress, 0.0, "RBF anchors");

  // Anchors: thinned margins (moving with their tooth) and thinned scan border near them (fixed).
  std::vector<int> anchor_vertex, anchor_tooth;
  for (int t = 0; t < nt; ++t) {
    std::vector<int> thin;
    thin_loop(arch, parts.teeth[static_cast<size_t>(t)].margin, options.anchor_spacing, thin);
    for (int v : thin) {
      anchor_vertex.push_back(v);
      anchor_tooth.push_back(t);
    }
  }
  const size_t num_tooth_anchors = anchor_vertex.size();
  std::vector<Vec3> tooth_anchor_pos;
  for (int v : anchor_vertex) tooth_anchor_pos.push_back(arch.positions[static_cast<size_t>(v)] - origin);
  const detail::PointGrid tooth_grid(tooth_anchor_pos, h);
  // Blend anchors: kept when no margin anchor and no kept blend anchor lies within their spacing.
  std::vector<size_t> blend_kept;
  if (!options.blend_anchors.empty()) {
    double s = options.blend_anchor_spacing;
    for (const BlendAnchor& b : options.blend_anchors) s = std::max(s, b.spacing);
    detail::SpacedSet near_margin(s), kept(s);
    for (const Vec3& p : tooth_anchor_pos) near_margin.insert(p);
    for (size_t k = 0; k < options.blend_anchors.size(); ++k) {
      const BlendAnchor& b = options.blend_anchors[k];
      if (b.vertex < 0 || b.vertex >= arch.num_vertices() ||
          parts.vertex_tooth[static_cast<size_t>(b.vertex)] >= 0) {
        throw InvalidInput("RBF gum morph: a blend anchor is not a gum vertex of this arch");
      }
      for (int t : b.tooth) {
        if (t >= nt) throw InvalidInput("RBF gum morph: a blend anchor names a tooth that does not exist");
      }
      const Vec3 p = arch.positions[static_cast<size_t>(b.vertex)] - origin;
      const double sk = b.spacing > 0.0 ? b.spacing : s;
      if (near_margin.near(p, sk) || !kept.add(p, sk)) continue;
      blend_kept.push_back(k);
      anchor_vertex.push_back(b.vertex);
      anchor_tooth.push_back(-2);
    }
  }
  const size_t num_moving_anchors = anchor_vertex.size();
  // The gum that can move: within the support of a moving anchor (margin or blend).
  std::vector<Vec3> moving_pos;
  for (int v : anchor_vertex) moving_pos.push_back(arch.positions[static_cast<size_t>(v)] - origin);
  const detail::PointGrid moving_grid(std::move(moving_pos), h);
  // Fixed anchors: scan border vertices within the support of a tooth anchor, thinned in space (a
  // border vertex is kept when no kept one lies within the spacing).
  std::vector<char> flag_storage;
  const std::span<const char> flags =
      detail::border_flags_or_computed(arch, options.border_flags, flag_storage);
  {
    detail::SpacedSet kept(options.anchor_spacing);
    for (int v = 0; v < arch.num_vertices(); ++v) {
      if (flags[static_cast<size_t>(v)] != 1 || parts.vertex_tooth[static_cast<size_t>(v)] >= 0) continue;
      const Vec3 p = arch.positions[static_cast<size_t>(v)] - origin;
      if (!moving_grid.any_within(p) || !kept.add(p, options.anchor_spacing)) continue;
      anchor_vertex.push_back(v);
      anchor_tooth.push_back(-1);
    }
  }
  // Border anchors closer than border_follow_distance to a tooth margin follow that tooth in part
  // (weight 1 - smoothstep(d / D) per tooth, normalised when they sum above 1); the rest stay fixed.
  const double follow = options.border_follow_distance;
  auto follow_weights = [&](const Vec3& p, std::vector<double>& b) {
    std::fill(b.begin(), b.end(), 0.0);
    if (!(follow > 0.0)) return false;
    std::vector<double> d(b.size(), follow);
    tooth_grid.for_each_within(p, [&](int i, double r) {
      const auto t = static_cast<size_t>(anchor_tooth[static_cast<size_t>(i)]);
      d[t] = std::min(d[t], r);
    });
    double sum = 0;
    for (size_t t = 0; t < b.size(); ++t) {
      const double x = std::min(d[t] / follow, 1.0);
      b[t] = 1.0 - x * x * (3.0 - 2.0 * x);
      sum += b[t];
    }
    if (sum > 1.0)
      for (double& x : b) x /= sum;
    return sum > 0.0;
  };
  const auto na = static_cast<int>(anchor_vertex.size());
  std::vector<Vec3> anchor_pos;
  for (int v : anchor_vertex) anchor_pos.push_back(arch.positions[static_cast<size_t>(v)] - origin);
  const detail::PointGrid grid(anchor_pos, h);

  // Interpolation matrix (sparse: compact support) and its factorisation.
  report(options.progress, 0.1, "RBF factorisation");
  std::vector<Eigen::Triplet<double>> trip;
  for (int i = 0; i < na; ++i) {
    grid.for_each_within(anchor_pos[static_cast<size_t>(i)], [&](int j, double r) {
      double a = rbf_kernel(options.kernel, r, h);
      if (i == j) a += options.regularization;
      trip.emplace_back(i, j, a);
    });
  }
  Eigen::SparseMatrix<double> a(na, na);
  a.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  if (solver.info() != Eigen::Success) {
    throw Error(
        "RBF gum morph: the anchor interpolation matrix could not be factorised (anchors too close?)");
  }
  // Right-hand sides: anchors of tooth T carry [q; 1] in columns 4T..4T+3; fixed anchors carry 0.
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(na, 4 * nt);
  for (size_t i = 0; i < num_tooth_anchors; ++i) {
    const int t = anchor_tooth[i];
    q.block<1, 3>(static_cast<Eigen::Index>(i), 4 * t) = anchor_pos[i].transpose();
    q(static_cast<Eigen::Index>(i), 4 * t + 3) = 1.0;
  }
  for (size_t k = 0; k < blend_kept.size(); ++k) {
    const BlendAnchor& b = options.blend_anchors[blend_kept[k]];
    const auto i = static_cast<Eigen::Index>(num_tooth_anchors + k);
    for (int j = 0; j < 2; ++j) {
      const int t = b.tooth[static_cast<size_t>(j)];
      const double x = b.weight[static_cast<size_t>(j)];
      if (t < 0 || x == 0.0) continue;
      q.block<1, 3>(i, 4 * t) += x * anchor_pos[static_cast<size_t>(i)].transpose();
      q(i, 4 * t + 3) += x;
    }
  }
  {
    std::vector<double> b(static_cast<size_t>(nt));
    for (size_t i = num_moving_anchors; i < static_cast<size_t>(na); ++i) {
      if (!follow_weights(anchor_pos[i], b)) continue;
      for (int t = 0; t < nt; ++t) {
        const double x = b[static_cast<size_t>(t)];
        q.block<1, 3>(static_cast<Eigen::Index>(i), 4 * t) = x * anchor_pos[i].transpose();
        q(static_cast<Eigen::Index>(i), 4 * t + 3) = x;
      }
    }
  }
  const Eigen::MatrixXd w = solver.solve(q);
  if (solver.info() != Eigen::Success || !w.allFinite()) {
    throw Error("RBF gum morph: solving for the anchor coefficients failed");
  }
  // Sparse rows of the coefficients: per anchor only the teeth it carries noticeably.
  report(options.progress, 0.4, "RBF weights");
  const SparseRows rows = sparse_rows(w, nt, options.weight_tolerance * 1e-3);

  // Free gum vertices: not on a tooth, not on the scan border (unless it follows a tooth), within the
  // support of a tooth anchor.
  std::vector<int> free_vertices;
  for (int v = 0; v < arch.num_vertices(); ++v) {
    if (parts.vertex_tooth[static_cast<size_t>(v)] >= 0 || flags[static_cast<size_t>(v)] == 2) continue;
    const Vec3 p = arch.positions[static_cast<size_t>(v)] - origin;
    if (flags[static_cast<size_t>(v)] == 1) {
      // A border vertex moves only where it follows a tooth (within border_follow_distance of a margin).
      if (!(follow > 0.0)) continue;
      bool near = false;
      tooth_grid.for_each_within(p, [&](int, double r) { near = near || r < follow; });
      if (!near) continue;
    }
    if (moving_grid.any_within(p)) free_vertices.push_back(v);
  }
  // Each tooth's border release (only with the border fixed), evaluated in the same pass as the weights.
  const Anchors anchors{anchor_tooth,       anchor_pos, num_tooth_anchors,
                        num_moving_anchors, blend_kept, tooth_grid};
  // Release coefficients kept down to 10x the weights' tolerance (measured on iosseg-048 / -068: positions
  // within 7e-5 mm of keeping them all, half the work).
  const double release_keep = 10.0 * options.weight_tolerance;
  const SparseRows release = follow == 0.0 && options.border_release_distance > 0.0
                                 ? release_rows(anchors, solver, options, nt, release_keep)
                                 : SparseRows{};
  const SparseRows* more = release.offsets.empty() ? nullptr : &release;
  const std::vector<int> fv = free_vertices;
  GumWeights out = gather_weights(origin, std::move(free_vertices), more ? 2 * nt : nt,
                                  options.weight_tolerance, [&](size_t i, double* g) {
                                    const Vec3 p = arch.positions[static_cast<size_t>(fv[i])] - origin;
                                    evaluate_rows(grid, rows, more, nt, options, p, g);
                                  });
  if (more) {
    report(options.progress, 0.9, "RBF border release");
    split_release(arch, parts, flags, options, origin, anchors, grid, rows, release, out);
  }
  report(options.progress, 1.0, "RBF weights");
  return out;
}

}  // namespace orthoset
