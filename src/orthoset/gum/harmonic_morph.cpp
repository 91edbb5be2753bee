#include "orthoset/gum/harmonic_morph.hpp"

// Eigen's CHOLMOD wrapper trips GCC's -Wnull-dereference inside Eigen's own sparse headers (a false
// positive of the optimiser's path analysis), so that warning is off for this file only.
#if ORTHOSET_HAVE_CHOLMOD && defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wnull-dereference"
#endif

#include <fmt/core.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#if ORTHOSET_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif
#include <algorithm>
#include <cmath>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "orthoset/mesh/topology.hpp"

namespace orthoset {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

// Cotangent Laplacian (positive semi-definite form: L_ii = sum_j w_ij, L_ij = -w_ij) and lumped areas.
void cotan_laplacian(const Mesh& mesh, SpMat& l, Eigen::VectorXd& area) {
  const int n = mesh.num_vertices();
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(mesh.faces.size() * 12);
  area = Eigen::VectorXd::Zero(n);
  for (const Face& f : mesh.faces) {
    const Vec3& a = mesh.positions[static_cast<size_t>(f[0])];
    const Vec3& b = mesh.positions[static_cast<size_t>(f[1])];
    const Vec3& c = mesh.positions[static_cast<size_t>(f[2])];
    const double dbl = (b - a).cross(c - a).norm();
    for (int k = 0; k < 3; ++k) area[f[static_cast<size_t>(k)]] += dbl / 6.0;
    if (dbl < 1e-14) continue;
    for (int k = 0; k < 3; ++k) {
      // Angle at corner k is opposite edge (k+1, k+2).
      const int i = f[static_cast<size_t>((k + 1) % 3)], j = f[static_cast<size_t>((k + 2) % 3)];
      const Vec3& o = mesh.positions[static_cast<size_t>(f[static_cast<size_t>(k)])];
      const Vec3 u = mesh.positions[static_cast<size_t>(i)] - o,
                 v = mesh.positions[static_cast<size_t>(j)] - o;
      const double w = std::clamp(u.dot(v) / dbl, 0.0, 1e3) * 0.5 + 1e-4;  // cot / 2, clamped
      trip.emplace_back(i, j, -w);
      trip.emplace_back(j, i, -w);
      trip.emplace_back(i, i, w);
      trip.emplace_back(j, j, w);
    }
  }
  l.resize(n, n);
  l.setFromTriplets(trip.begin(), trip.end());
  for (int v = 0; v < n; ++v) area[v] = std::max(area[v], 1e-10);
}

}  // namespace

GumWeights harmonic_gum_weights(const Mesh& arch, const ArchParts& parts,
                                const HarmonicMorphOptions& options) {
  if (parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput(
        "harmonic gum morph: the segmentation does not belong to this arch (vertex counts differ)");
  }
  if (options.order != 1 && options.order != 2)
    throw InvalidInput("harmonic gum morph: order must be 1 or 2");
  if (!(options.fixed_distance > 0.0))
    throw InvalidInput("harmonic gum morph: fixed_distance must be > 0 mm");
  const Vec3 origin = bounding_box(arch).center();
  const int nt = static_cast<int>(parts.teeth.size());
  const int n = arch.num_vertices();
  report(options.progress, 0.0, "Laplacian");

  // Free vertices: gum, not on the scan border, within fixed_distance of a margin.
  std::vector<Vec3> margin_pos;
  for (const auto& tooth : parts.teeth) {
    for (int v : tooth.margin) margin_pos.push_back(arch.positions[static_cast<size_t>(v)]);
  }
  const detail::PointGrid grid(margin_pos, options.fixed_distance);
  const MeshTopology topo(arch);
  std::vector<int> free_vertices, index(static_cast<size_t>(n), -1), known_index(static_cast<size_t>(n), -1);
  int nk = 0;
  for (int v = 0; v < n; ++v) {
    bool is_free = false;
    if (parts.vertex_tooth[static_cast<size_t>(v)] < 0 && !topo.is_boundary_vertex(v) &&
        !topo.vertex_faces(v).empty()) {
      grid.for_each_within(arch.positions[static_cast<size_t>(v)], [&](int, double) { is_free = true; });
    }
    if (is_free) {
      index[static_cast<size_t>(v)] = static_cast<int>(free_vertices.size());
      free_vertices.push_back(v);
    } else {
      known_index[static_cast<size_t>(v)] = nk++;
    }
  }
  const int nu = static_cast<int>(free_vertices.size());
  if (nu == 0) return gather_weights(origin, {}, nt, options.weight_tolerance, [](size_t, double*) {});

  SpMat l;
  Eigen::VectorXd area;
  cotan_laplacian(arch, l, area);
  // Selection matrices: rows of the free vertices, columns split into free and known.
  std::vector<Eigen::Triplet<double>> su, sk;
  for (int v = 0; v < n; ++v) {
    if (index[static_cast<size_t>(v)] >= 0) {
      su.emplace_back(index[static_cast<size_t>(v)], v, 1.0);
    } else {
      sk.emplace_back(known_index[static_cast<size_t>(v)], v, 1.0);
    }
  }
  SpMat pu(nu, n), pk(nk, n);
  pu.setFromTriplets(su.begin(), su.end());
  pk.setFromTriplets(sk.begin(), sk.end());
  SpMat ku;  // rows of the operator for the free vertices (nu x n)
  if (options.order == 1) {
    ku = pu * l;
  } else {
    const SpMat minv_l = area.cwiseInverse().asDiagonal() * l;
    ku = (pu * l) * minv_l;
  }
  const SpMat kuu = ku * pu.transpose();
  const SpMat kuk = ku * pk.transpose();
  // Known values: tooth vertices carry [q; 1] in their tooth's four columns, fixed gum 0.
  std::vector<Eigen::Triplet<double>> bt;
  for (int v = 0; v < n; ++v) {
    const int t = parts.vertex_tooth[static_cast<size_t>(v)];
    if (t < 0) continue;
    const Vec3 p = arch.positions[static_cast<size_t>(v)] - origin;
    const int r = known_index[static_cast<size_t>(v)];
    for (int c = 0; c < 3; ++c) bt.emplace_back(r, 4 * t + c, p[c]);
    bt.emplace_back(r, 4 * t + 3, 1.0);
  }
  SpMat bk(nk, 4 * nt);
  bk.setFromTriplets(bt.begin(), bt.end());
  const Eigen::MatrixXd rhs = -Eigen::MatrixXd(kuk * bk);

  report(options.progress, 0.3, "Cholesky factorisation");
#if ORTHOSET_HAVE_CHOLMOD
  Eigen::CholmodSupernodalLLT<SpMat> solver(kuu);
#else
  Eigen::SimplicialLLT<SpMat> solver(kuu);
#endif
  if (solver.info() != Eigen::Success) {
    throw Error(
        fmt::format("harmonic gum morph: the order-{} system of {} free gum vertices could not be "
                    "factorised (a free gum region with no fixed vertex?)",
                    options.order, nu));
  }
  report(options.progress, 0.6, "solves");
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (!x.allFinite()) throw Error("harmonic gum morph: the solve produced non-finite weights");
  report(options.progress, 0.9, "weights");
  GumWeights out = gather_weights(origin, std::move(free_vertices), nt, options.weight_tolerance,
                                  [&](size_t i, double* g) {
                                    for (int c = 0; c < 4 * nt; ++c)
                                      g[c] = x(static_cast<Eigen::Index>(i), c);
                                  });
  report(options.progress, 1.0, "weights");
  return out;
}

}  // namespace orthoset
