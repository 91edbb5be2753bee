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

// Per vertex: 1 on the border of the surface (an edge with one face), 2 when no face uses it, else 0.
// A lean replacement for MeshTopology here (which cost ~2 s of the precompute at 392k vertices): one
// sort of the 3F undirected edges.
std::vector<char> border_flags(const Mesh& arch) {
  std::vector<std::uint64_t> edges;
  edges.reserve(arch.faces.size() * 3);
  std::vector<char> flag(arch.positions.size(), 2);
  for (const Face& f : arch.faces) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(f[static_cast<size_t>(k)]);
      const auto b = static_cast<std::uint32_t>(f[static_cast<size_t>((k + 1) % 3)]);
      flag[a] = 0;
      edges.push_back(a < b ? (std::uint64_t{a} << 32 | b) : (std::uint64_t{b} << 32 | a));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) {
      flag[static_cast<size_t>(edges[i] >> 32)] = 1;
      flag[static_cast<size_t>(edges[i] & 0xFFFFFFFFu)] = 1;
    }
    i = j;
  }
  return flag;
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
  // Fixed anchors: scan border vertices within the support of a tooth anchor, thinned in space (a
  // border vertex is kept when no kept one lies within the spacing).
  const std::vector<char> flags = border_flags(arch);
  {
    std::vector<Vec3> kept;
    std::unordered_map<std::uint64_t, std::vector<size_t>> cells;
    const double cell = std::max(options.anchor_spacing, 1e-3);
    auto key = [&](const Vec3& p, int dx, int dy, int dz) {
      const auto c = [&](double x, int d) {
        return static_cast<std::uint64_t>(
            static_cast<std::uint32_t>(static_cast<int>(std::floor(x / cell)) + d) & 0x1FFFFF);
      };
      return c(p.x(), dx) << 42 | c(p.y(), dy) << 21 | c(p.z(), dz);
    };
    for (int v = 0; v < arch.num_vertices(); ++v) {
      if (flags[static_cast<size_t>(v)] != 1 || parts.vertex_tooth[static_cast<size_t>(v)] >= 0) continue;
      const Vec3 p = arch.positions[static_cast<size_t>(v)] - origin;
      if (!tooth_grid.any_within(p)) continue;
      bool close = false;
      for (int dx = -1; dx <= 1 && !close; ++dx) {
        for (int dy = -1; dy <= 1 && !close; ++dy) {
          for (int dz = -1; dz <= 1 && !close; ++dz) {
            const auto it = cells.find(key(p, dx, dy, dz));
            if (it == cells.end()) continue;
            for (size_t i : it->second) close = close || (kept[i] - p).norm() < options.anchor_spacing;
          }
        }
      }
      if (close) continue;
      cells[key(p, 0, 0, 0)].push_back(kept.size());
      kept.push_back(p);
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
  {
    std::vector<double> b(static_cast<size_t>(nt));
    for (size_t i = num_tooth_anchors; i < static_cast<size_t>(na); ++i) {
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
    if (tooth_grid.any_within(p)) free_vertices.push_back(v);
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
