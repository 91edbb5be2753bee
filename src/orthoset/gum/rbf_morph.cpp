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
      !(options.border_follow_distance >= 0.0)) {
    throw InvalidInput(
        "RBF gum morph: support_radius must be > 0 mm, anchor_spacing and border_follow_distance >= 0 mm");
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
  const std::vector<char> flags = detail::border_flags(arch);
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
  std::vector<int> row_offsets(static_cast<size_t>(na) + 1, 0), row_tooth;
  std::vector<Eigen::Vector4d> row_w;
  const double keep = options.weight_tolerance * 1e-3;
  for (int i = 0; i < na; ++i) {
    for (int t = 0; t < nt; ++t) {
      const Eigen::Vector4d c = w.block<1, 4>(i, 4 * t).transpose();
      if (0.35 * c.head<3>().norm() + 3.0 * std::abs(c[3]) >= keep) {
        row_tooth.push_back(t);
        row_w.push_back(c);
      }
    }
    row_offsets[static_cast<size_t>(i) + 1] = static_cast<int>(row_tooth.size());
  }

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
  const std::vector<int> fv = free_vertices;
  GumWeights out = gather_weights(
      origin, std::move(free_vertices), nt, options.weight_tolerance, [&](size_t i, double* g) {
        const Vec3 p = arch.positions[static_cast<size_t>(fv[i])] - origin;
        grid.for_each_within(p, [&](int j, double r) {
          const double phi = rbf_kernel(options.kernel, r, h);
          const auto b = static_cast<size_t>(row_offsets[static_cast<size_t>(j)]);
          const auto e = static_cast<size_t>(row_offsets[static_cast<size_t>(j) + 1]);
          for (size_t k = b; k < e; ++k) {
            double* gt = g + 4 * row_tooth[k];
            for (int c = 0; c < 4; ++c) gt[c] += phi * row_w[k][c];
          }
        });
      });
  report(options.progress, 1.0, "RBF weights");
  return out;
}

}  // namespace orthoset
