// Principal curvatures by a weighted least-squares quadric ("jet") fit in each vertex's tangent frame.
//
// For every vertex v: gather the vertices reachable from v through mesh edges that lie within
// `radius` (Euclidean) of v (the one-ring always, the two-ring too when the ring is too small to fit),
// express them in a frame (u, w, n) with n the area-weighted vertex normal, fit
//   z = a x² + b xy + c y² + d x + e y + f
// with weights falling smoothly from 1 at v to 1/4 at the farthest neighbour, and read the principal
// curvatures off the fitted graph's first and second fundamental forms at the origin. The linear terms absorb
// an imprecise vertex normal and the constant absorbs noise on v itself, so one noisy vertex does not spike
// its own curvature. Gathering along edges (not a k-d tree ball) keeps the two sides of a thin wall or a
// narrow gap apart.
#include "orthoset/geometry/curvature.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <span>

#include "orthoset/mesh/measures.hpp"

namespace orthoset {
namespace {

// Vertex one-rings in CSR form, built in O(F) plus a small sort per vertex (in parallel): cheaper than
// a full MeshTopology, of which curvature needs only the neighbours.
struct Adjacency {
  std::vector<int> offsets, list;
  std::span<const int> operator()(int v) const {
    const auto b = static_cast<size_t>(offsets[static_cast<size_t>(v)]);
    return {list.data() + b, static_cast<size_t>(offsets[static_cast<size_t>(v) + 1]) - b};
  }
};

Adjacency vertex_adjacency(const Mesh& mesh) {
  const auto nv = static_cast<size_t>(mesh.num_vertices());
  std::vector<int> start(nv + 1, 0);
  for (const Face& f : mesh.faces) {
    for (int v : f) start[static_cast<size_t>(v) + 1] += 2;
  }
  for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<int> raw(static_cast<size_t>(start[nv]));
  std::vector<int> cursor(start.begin(), start.end() - 1);
  for (const Face& f : mesh.faces) {
    for (size_t k = 0; k < 3; ++k) {
      const auto v = static_cast<size_t>(f[k]);
      raw[static_cast<size_t>(cursor[v]++)] = f[(k + 1) % 3];
      raw[static_cast<size_t>(cursor[v]++)] = f[(k + 2) % 3];
    }
  }
  // Sort and deduplicate each ring in place; count what is left.
  std::vector<int> kept(nv, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v < r.end(); ++v) {
      const auto b = raw.begin() + start[v], e = raw.begin() + start[v + 1];
      std::sort(b, e);
      kept[v] = static_cast<int>(std::unique(b, e) - b);
    }
  });
  Adjacency a;
  a.offsets.assign(nv + 1, 0);
  for (size_t v = 0; v < nv; ++v) a.offsets[v + 1] = a.offsets[v] + kept[v];
  a.list.resize(static_cast<size_t>(a.offsets[nv]));
  for (size_t v = 0; v < nv; ++v) {
    std::copy_n(raw.begin() + start[v], kept[v], a.list.begin() + a.offsets[v]);
  }
  return a;
}

struct Scratch {
  std::vector<int> stamp;  // per vertex: id of the last query that visited it
  std::vector<int> queue;  // BFS queue, also the gathered neighbourhood
  std::vector<Vec3> rel;   // positions of the neighbourhood relative to v (rel[0] = 0)
  double max_d2 = 0.0;     // largest squared distance in rel
  int query = 0;
};

struct VertexCurvature {
  double k_max = 0.0, k_min = 0.0;
  Vec3 dir_max = Vec3::Zero(), dir_min = Vec3::Zero();
};

// Any unit vector perpendicular to n.
Vec3 perpendicular(const Vec3& n) {
  const Vec3 t = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (t - t.dot(n) * n).normalized();
}

// Gathers the neighbourhood of v into s.queue (v first). Never allocates once the scratch is sized.
void gather(const Mesh& mesh, const Adjacency& adj, int v, double radius, Scratch& s) {
  if (++s.query == 0) {  // wrapped: reset stamps
    std::fill(s.stamp.begin(), s.stamp.end(), 0);
    s.query = 1;
  }
  const int q = s.query;
  s.queue.clear();
  s.rel.clear();
  s.queue.push_back(v);
  s.rel.push_back(Vec3::Zero());
  s.max_d2 = 0.0;
  s.stamp[static_cast<size_t>(v)] = q;
  const Vec3& p = mesh.positions[static_cast<size_t>(v)];
  const double r2 = radius * radius;
  // Ring 1 always; beyond it only vertices within radius. Widen to ring 2 when ring 1 is tiny.
  for (int u : adj(v)) {
    s.stamp[static_cast<size_t>(u)] = q;
    s.queue.push_back(u);
    s.rel.push_back(mesh.positions[static_cast<size_t>(u)] - p);
    s.max_d2 = std::max(s.max_d2, s.rel.back().squaredNorm());
  }
  size_t head = 1;
  const size_t ring1_end = s.queue.size();
  const bool need_ring2 = ring1_end < 7;
  while (head < s.queue.size()) {
    const int x = s.queue[head];
    const bool in_ring1 = head < ring1_end;
    ++head;
    for (int u : adj(x)) {
      if (s.stamp[static_cast<size_t>(u)] == q) continue;
      const Vec3 d = mesh.positions[static_cast<size_t>(u)] - p;
      const double d2 = d.squaredNorm();
      if (d2 <= r2 || (need_ring2 && in_ring1)) {
        s.stamp[static_cast<size_t>(u)] = q;
        s.queue.push_back(u);
        s.rel.push_back(d);
        s.max_d2 = std::max(s.max_d2, d2);
      }
    }
  }
}

VertexCurvature fit(const Scratch& s, const Vec3& normal) {
  VertexCurvature out;
  const size_t count = s.rel.size();
  if (normal.squaredNorm() < 0.5 || count < 4 || s.max_d2 <= 0.0) return out;
  const Vec3 n = normal;
  const Vec3 tu = perpendicular(n);
  const Vec3 tw = n.cross(tu);
  const double inv_scale = 1.0 / std::sqrt(s.max_d2);

  // Normal equations of the weighted fit in coordinates scaled to the neighbourhood size, accumulated
  // by hand (the 21 distinct entries of the symmetric 6x6 matrix): this loop is the hot spot.
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  double m[21] = {};
  double rhs[6] = {};
  for (size_t i = 0; i < count; ++i) {
    const Vec3 d = s.rel[i] * inv_scale;
    const double x = d.dot(tu), y = d.dot(tw), z = d.dot(n);
    const double rho2 = x * x + y * y;
    const double fall = 1.0 - 0.5 * rho2;  // smooth falloff, 1 at v, 1/4 at the farthest point
    const double w = fall * fall;
    const double row[6] = {x * x, x * y, y * y, x, y, 1.0};
    int k = 0;
    for (int r = 0; r < 6; ++r) {
      const double wr = w * row[r];
      rhs[r] += wr * z;
      for (int c2 = r; c2 < 6; ++c2) m[k++] += wr * row[c2];
    }
  }
  Mat6 ata;
  {
    int k = 0;
    for (int r = 0; r < 6; ++r) {
      for (int c2 = r; c2 < 6; ++c2) ata(r, c2) = ata(c2, r) = m[k++];
    }
  }
  const Vec6 atb = Eigen::Map<const Vec6>(rhs);
  double a = 0, b = 0, c = 0, dx = 0, dy = 0;
  bool ok = false;
  if (count >= 7) {
    Eigen::LDLT<Mat6> ldlt(ata);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > 1e-10) {
      const Vec6 sol = ldlt.solve(atb);
      if (sol.allFinite()) {
        a = sol[0], b = sol[1], c = sol[2], dx = sol[3], dy = sol[4];
        ok = true;
      }
    }
  }
  if (!ok) {
    // Too few or degenerate points: z = a x² + b xy + c y² through v, normal taken as exact.
    const Eigen::Matrix3d m3 = ata.topLeftCorner<3, 3>();
    const Eigen::Vector3d b3 = atb.head<3>();
    Eigen::LDLT<Eigen::Matrix3d> ldlt(m3);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.rcond() < 1e-10) return out;
    const Eigen::Vector3d sol = ldlt.solve(b3);
    if (!sol.allFinite()) return out;
    a = sol[0], b = sol[1], c = sol[2];
  }
  // Back to mm: z = S z'(x/S, y/S): quadratic coefficients divide by S, slopes stay.
  a *= inv_scale, b *= inv_scale, c *= inv_scale;

  // Fundamental forms of the graph (x, y, z(x, y)) at the origin, normal on the +z (outward) side.
  const double wnorm = std::sqrt(1.0 + dx * dx + dy * dy);
  Eigen::Matrix2d first, second;
  first << 1.0 + dx * dx, dx * dy, dx * dy, 1.0 + dy * dy;
  second << 2.0 * a / wnorm, b / wnorm, b / wnorm, 2.0 * c / wnorm;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(second, first);
  if (eig.info() != Eigen::Success) return out;
  // The graph bends towards +z where II > 0, i.e. towards the outward normal: concave. The header's
  // convention is positive for convex, so curvature = -eigenvalue; eigenvalues come ascending.
  const Eigen::Vector2d kappa = eig.eigenvalues();
  const Eigen::Matrix2d vecs = eig.eigenvectors();
  const Vec3 xu = tu + dx * n, xw = tw + dy * n;  // tangent vectors of the graph in world frame
  auto direction = [&](int i) {
    const Vec3 t = vecs(0, i) * xu + vecs(1, i) * xw;
    const double len = t.norm();
    return len > 0.0 ? Vec3(t / len) : tu;
  };
  out.k_max = -kappa[0];
  out.k_min = -kappa[1];
  out.dir_max = direction(0);
  out.dir_min = direction(1);
  return out;
}

}  // namespace

std::vector<double> Curvature::mean() const {
  std::vector<double> h(k_max.size());
  for (size_t i = 0; i < h.size(); ++i) h[i] = 0.5 * (k_max[i] + k_min[i]);
  return h;
}

std::vector<double> Curvature::gaussian() const {
  std::vector<double> g(k_max.size());
  for (size_t i = 0; i < g.size(); ++i) g[i] = k_max[i] * k_min[i];
  return g;
}

Curvature principal_curvature(const Mesh& mesh, const CurvatureOptions& options) {
  validate(mesh, "principal_curvature input");
  const int nv = mesh.num_vertices();
  Curvature result;
  result.k_max.assign(static_cast<size_t>(nv), 0.0);
  result.k_min.assign(static_cast<size_t>(nv), 0.0);
  result.dir_max.assign(static_cast<size_t>(nv), Vec3::Zero());
  result.dir_min.assign(static_cast<size_t>(nv), Vec3::Zero());
  if (nv == 0) return result;
  report(options.progress, 0.0, "curvature: connectivity");
  const Adjacency adj = vertex_adjacency(mesh);
  const std::vector<Vec3> normals = vertex_normals(mesh);
  const double radius = std::max(0.0, options.radius);

  tbb::enumerable_thread_specific<Scratch> scratch([nv] {
    Scratch s;
    s.stamp.assign(static_cast<size_t>(nv), 0);
    s.queue.reserve(256);
    s.rel.reserve(256);
    return s;
  });
  // Chunks so that progress is reported from the calling thread between parallel sweeps.
  const int chunks = nv > 20000 ? 20 : 1;
  for (int c = 0; c < chunks; ++c) {
    const int begin = static_cast<int>(static_cast<long long>(nv) * c / chunks);
    const int end = static_cast<int>(static_cast<long long>(nv) * (c + 1) / chunks);
    tbb::parallel_for(tbb::blocked_range<int>(begin, end, 512), [&](const tbb::blocked_range<int>& range) {
      Scratch& s = scratch.local();
      for (int v = range.begin(); v < range.end(); ++v) {
        gather(mesh, adj, v, radius, s);
        const VertexCurvature k = fit(s, normals[static_cast<size_t>(v)]);
        const auto i = static_cast<size_t>(v);
        result.k_max[i] = k.k_max;
        result.k_min[i] = k.k_min;
        result.dir_max[i] = k.dir_max;
        result.dir_min[i] = k.dir_min;
      }
    });
    report(options.progress, static_cast<double>(c + 1) / chunks, "curvature");
  }
  return result;
}

}  // namespace orthoset
