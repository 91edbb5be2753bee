#include "orthoset/collision/bvh.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "orthoset/collision/traversal_stack.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {

namespace {

struct Builder {
  const Mesh& mesh;
  BoundingVolume volume;
  BvhSplit split_rule;
  int leaf_size;
  std::vector<int> order;      // face indices, permuted as the tree is built
  std::vector<Vec3> centroid;  // per face
  std::vector<BvhNode>& nodes;
  int max_depth = 0;

  void fit(BvhNode& node, int begin, int end) const {
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
    if (volume == BoundingVolume::kObb) {
      Vec3 mean = Vec3::Zero();
      for (int i = begin; i < end; ++i)
        for (int k : mesh.faces[static_cast<size_t>(order[static_cast<size_t>(i)])])
          mean += mesh.positions[static_cast<size_t>(k)];
      mean /= 3.0 * (end - begin);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (int i = begin; i < end; ++i)
        for (int k : mesh.faces[static_cast<size_t>(order[static_cast<size_t>(i)])]) {
          const Vec3 d = mesh.positions[static_cast<size_t>(k)] - mean;
          cov += d * d.transpose();
        }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      axes = eig.eigenvectors();
      axes.col(2) = axes.col(0).cross(axes.col(1)).normalized();
      axes.col(0).normalize();
      axes.col(1) = axes.col(2).cross(axes.col(0));
      if (!axes.allFinite()) axes = Eigen::Matrix3d::Identity();
    }
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (int i = begin; i < end; ++i)
      for (int k : mesh.faces[static_cast<size_t>(order[static_cast<size_t>(i)])]) {
        const Vec3 q = axes.transpose() * mesh.positions[static_cast<size_t>(k)];
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
    node.axes = axes;
    node.center = axes * (0.5 * (lo + hi));
    node.half = 0.5 * (hi - lo);
    double r2 = 0.0;
    for (int i = begin; i < end; ++i)
      for (int k : mesh.faces[static_cast<size_t>(order[static_cast<size_t>(i)])])
        r2 = std::max(r2, (mesh.positions[static_cast<size_t>(k)] - node.center).squaredNorm());
    node.radius = std::sqrt(r2);
  }

  // A way to split order[begin, end): at the median along a box axis, or at a cut of the centroids'
  // projection on it.
  struct Cut {
    int axis = 0;
    bool median = true;
    double at = 0.0;  // mm, along the axis (not median)
  };

  double centroid_along(int f, const Vec3& dir) const { return centroid[static_cast<size_t>(f)].dot(dir); }

  // Partitions order[begin, end) by `cut` and returns the first index of the second part.
  int apply(const BvhNode& node, const Cut& cut, int begin, int end) {
    const Vec3 dir = node.axes.col(cut.axis);
    const auto first = order.begin() + begin, last = order.begin() + end;
    if (cut.median) {
      const int mid = begin + (end - begin) / 2;
      std::nth_element(first, order.begin() + mid, last,
                       [&](int x, int y) { return centroid_along(x, dir) < centroid_along(y, dir); });
      return mid;
    }
    return static_cast<int>(
        std::partition(first, last, [&](int f) { return centroid_along(f, dir) < cut.at; }) - order.begin());
  }

  // Surface-area cost of a part: the area of its fitted box (without the factor 8) times its size.
  double area_cost(int begin, int end) const {
    BvhNode c;
    fit(c, begin, end);
    const Vec3& h = c.half;
    return (h[0] * h[1] + h[1] * h[2] + h[2] * h[0]) * (end - begin);
  }

  // The K cheapest cuts of a binned sweep (32 bins of the centroids along each box axis; each bin's
  // vertices boxed in the node's frame, the cost of a cut the areas of the two sides' boxes times
  // their sizes), cheapest first.
  template <int K>
  std::array<std::pair<double, Cut>, K> binned_cuts(const BvhNode& node, int begin, int end) const {
    constexpr int kBins = 32;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    struct Bin {
      int n = 0;
      Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
      Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
    };
    const auto area = [](const Vec3& lo, const Vec3& hi) {
      const Vec3 e = (hi - lo).cwiseMax(0.0);
      return e[0] * e[1] + e[1] * e[2] + e[2] * e[0];
    };
    std::array<std::pair<double, Cut>, K> best;
    best.fill({kInf, Cut{}});
    const Eigen::Matrix3d to_box = node.axes.transpose();
    for (int ax = 0; ax < 3; ++ax) {
      const Vec3 dir = node.axes.col(ax);
      double lo_c = kInf, hi_c = -kInf;
      for (int i = begin; i < end; ++i) {
        const double p = centroid_along(order[static_cast<size_t>(i)], dir);
        lo_c = std::min(lo_c, p);
        hi_c = std::max(hi_c, p);
      }
      if (!(hi_c > lo_c)) continue;
      const double scale = kBins / (hi_c - lo_c);
      std::array<Bin, kBins> bins;
      for (int i = begin; i < end; ++i) {
        const int f = order[static_cast<size_t>(i)];
        Bin& bin = bins[static_cast<size_t>(
            std::clamp(static_cast<int>((centroid_along(f, dir) - lo_c) * scale), 0, kBins - 1))];
        ++bin.n;
        for (int k : mesh.faces[static_cast<size_t>(f)]) {
          const Vec3 q = to_box * mesh.positions[static_cast<size_t>(k)];
          bin.lo = bin.lo.cwiseMin(q);
          bin.hi = bin.hi.cwiseMax(q);
        }
      }
      std::array<double, kBins> right{};  // cost of bins [i, kBins)
      Bin acc;
      for (int i = kBins - 1; i > 0; --i) {
        const Bin& bin = bins[static_cast<size_t>(i)];
        acc = {acc.n + bin.n, acc.lo.cwiseMin(bin.lo), acc.hi.cwiseMax(bin.hi)};
        right[static_cast<size_t>(i)] = acc.n > 0 ? area(acc.lo, acc.hi) * acc.n : 0.0;
      }
      acc = Bin{};
      for (int i = 0; i + 1 < kBins; ++i) {
        const Bin& bin = bins[static_cast<size_t>(i)];
        acc = {acc.n + bin.n, acc.lo.cwiseMin(bin.lo), acc.hi.cwiseMax(bin.hi)};
        if (acc.n == 0 || acc.n == end - begin) continue;
        const double cost = area(acc.lo, acc.hi) * acc.n + right[static_cast<size_t>(i + 1)];
        if (cost >= best[K - 1].first) continue;
        best[K - 1] = {cost, Cut{ax, false, lo_c + (i + 1) / scale}};
        for (int k = K - 1;
             k > 0 && best[static_cast<size_t>(k)].first < best[static_cast<size_t>(k - 1)].first; --k)
          std::swap(best[static_cast<size_t>(k)], best[static_cast<size_t>(k - 1)]);
      }
    }
    return best;
  }

  // Splits order[begin, end) and returns the first index of the second part. kMedian, and nodes of
  // 2-3 triangles: at the median along the longest box axis. kSurfaceArea: of the median cut along
  // each box axis and the kBinnedCuts cheapest cuts of a binned sweep, the one whose two fitted boxes
  // have the smallest areas times sizes, down to depth kMaxAreaDepth (then kMedian, so that the
  // depth stays below the traversal stacks' limit: at most log2(n) more levels).
  int split(const BvhNode& node, int begin, int end, int depth) {
    constexpr int kBinnedCuts = 8;
    constexpr int kMaxAreaDepth = 64;
    Cut chosen;
    node.half.maxCoeff(&chosen.axis);
    if (split_rule == BvhSplit::kSurfaceArea && end - begin >= 4 && depth < kMaxAreaDepth) {
      std::array<Cut, 3 + kBinnedCuts> cuts;
      size_t n = 0;
      for (int ax = 0; ax < 3; ++ax) cuts[n++] = Cut{ax, true, 0.0};
      for (const auto& [cost, cut] : binned_cuts<kBinnedCuts>(node, begin, end))
        if (cost < std::numeric_limits<double>::infinity()) cuts[n++] = cut;
      double best = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < n; ++k) {
        const int mid = apply(node, cuts[k], begin, end);
        if (mid <= begin || mid >= end) continue;
        const double cost = area_cost(begin, mid) + area_cost(mid, end);
        if (cost < best) {
          best = cost;
          chosen = cuts[k];
        }
      }
    }
    return apply(node, chosen, begin, end);
  }

  void build(int index, int begin, int end, int depth) {
    max_depth = std::max(max_depth, depth);
    BvhNode& node = nodes[static_cast<size_t>(index)];
    fit(node, begin, end);
    if (end - begin <= leaf_size) {
      node.first = begin;
      node.count = end - begin;
      return;
    }
    const int mid = split(node, begin, end, depth);
    const int child = static_cast<int>(nodes.size());
    nodes.emplace_back();
    nodes.emplace_back();
    nodes[static_cast<size_t>(index)].first = child;
    nodes[static_cast<size_t>(index)].count = 0;
    build(child, begin, mid, depth + 1);
    build(child + 1, mid, end, depth + 1);
  }
};

Vec3 face_normal(const Mesh& m, const Face& f) {
  const Vec3& a = m.positions[static_cast<size_t>(f[0])];
  const Vec3 n =
      (m.positions[static_cast<size_t>(f[1])] - a).cross(m.positions[static_cast<size_t>(f[2])] - a);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3(Vec3::Zero());
}

Vec3 unit(const Vec3& v) {
  const double n = v.norm();
  return n > 0.0 ? Vec3(v / n) : v;
}

// Angle-weighted pseudo-normals (Bærentzen & Aanæs 2005) when every directed edge has exactly one
// opposite: closed, manifold, consistently oriented. Otherwise empty.
std::vector<TriangleNormals> pseudo_normals(const Mesh& m, const std::vector<int>& order) {
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(m.faces.size() * 3);
  auto key = [](int u, int v) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(u)) << 32) | static_cast<std::uint32_t>(v);
  };
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (!directed
               .emplace(key(m.faces[f][static_cast<size_t>(k)], m.faces[f][static_cast<size_t>((k + 1) % 3)]),
                        static_cast<int>(f))
               .second)
        return {};
  std::vector<Vec3> fn(m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f) fn[f] = face_normal(m, m.faces[f]);
  std::vector<Vec3> vn(m.positions.size(), Vec3::Zero());
  for (size_t f = 0; f < m.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Face& face = m.faces[f];
      const Vec3& p = m.positions[static_cast<size_t>(face[static_cast<size_t>(k)])];
      const Vec3 e1 = m.positions[static_cast<size_t>(face[static_cast<size_t>((k + 1) % 3)])] - p;
      const Vec3 e2 = m.positions[static_cast<size_t>(face[static_cast<size_t>((k + 2) % 3)])] - p;
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      vn[static_cast<size_t>(face[static_cast<size_t>(k)])] += angle * fn[f];
    }
  }
  std::vector<TriangleNormals> out(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    const size_t f = static_cast<size_t>(order[i]);
    const Face& face = m.faces[f];
    out[i].face = fn[f];
    for (size_t k = 0; k < 3; ++k) {
      const int u = face[k], v = face[(k + 1) % 3];
      const auto it = directed.find(key(v, u));
      if (it == directed.end()) return {};
      out[i].edge[k] = unit(fn[f] + fn[static_cast<size_t>(it->second)]);
      out[i].vertex[k] = unit(vn[static_cast<size_t>(u)]);
    }
  }
  return out;
}

// Upper bound on the distance from q to the convex hull of s (Gilbert's iteration: every iterate is
// a point of the hull, so its distance from q bounds the true one from above at any step).
double hull_distance_bound(const Vec3& q, const std::vector<Vec3>& s) {
  Vec3 x = s[0] - q;
  for (int it = 0; it < 32; ++it) {
    const double x2 = x.squaredNorm();
    if (x2 == 0.0) return 0.0;
    Vec3 w = s[0] - q;
    for (const Vec3& p : s)
      if (x.dot(p - q) < x.dot(w)) w = p - q;
    if (x2 - x.dot(w) <= 1e-3 * x2) break;  // |x| within 0.1% of the distance (duality gap)
    const Vec3 d = w - x;
    const double t = std::clamp(-x.dot(d) / d.squaredNorm(), 0.0, 1.0);
    x += t * d;
  }
  return x.norm();
}

// Support points of a node (BvhNode::hull_x) from candidate points `c` (relative to the node centre;
// every vertex of the node's triangles lies within c_eps of the candidates' hull): all of
// them when they fit (kSupportPoints), else the extremes along the box axes and then the farthest from the
// hull so far; the eps grows by the farthest candidate left out.
void set_support_points(BvhNode& node, std::vector<Vec3> c, double c_eps) {
  std::vector<Vec3> s;
  const auto add = [&s](const Vec3& p) {
    if (std::find(s.begin(), s.end(), p) == s.end()) s.push_back(p);
  };
  double eps = c_eps;
  constexpr size_t kPoints = kSupportPoints;
  if (c.size() <= kPoints) {
    for (const Vec3& p : c) add(p);
  } else {
    for (int i = 0; i < 3; ++i)
      for (double sign : {1.0, -1.0}) {
        const Vec3 u = sign * node.axes.col(i);
        add(*std::max_element(c.begin(), c.end(),
                              [&u](const Vec3& p, const Vec3& q) { return u.dot(p) < u.dot(q); }));
      }
    double far = 0.0;
    while (true) {
      far = 0.0;
      const Vec3* worst = nullptr;
      for (const Vec3& p : c) {
        const double d = hull_distance_bound(p, s);
        if (d > far) {
          far = d;
          worst = &p;
        }
      }
      if (s.size() >= kPoints || !worst) break;
      s.push_back(*worst);
    }
    eps += far;
  }
  for (size_t k = 0; k < kPoints; ++k) {
    const Vec3 p = node.axes.transpose() * s[std::min(k, s.size() - 1)];  // box frame
    node.hull_x[k] = static_cast<float>(p[0]);
    node.hull_y[k] = static_cast<float>(p[1]);
    node.hull_z[k] = static_cast<float>(p[2]);
  }
  // Rounded up, with room for the float rounding of the points (each coordinate within 2^-24 of its size).
  const double slack = 1e-6 * node.half.norm() + 1e-9;
  node.hull_eps = std::nextafter(static_cast<float>(eps + slack), std::numeric_limits<float>::infinity());
}

// Support points of every node, children before parents (they have larger indices): a leaf's
// candidates are its vertices; an internal node's the union of its children's points, with the
// larger of their eps added.
void set_support_points(std::vector<BvhNode>& nodes, std::span<const Triangle> tris,
                        std::vector<int>* count) {
  count->assign(nodes.size(), 0);
  for (size_t i = nodes.size(); i-- > 0;) {
    BvhNode& node = nodes[i];
    std::vector<Vec3> c;
    double c_eps = 0.0;
    if (node.leaf()) {
      (*count)[i] = node.count;
      for (int t = node.first; t < node.first + node.count; ++t)
        for (const Vec3& v : tris[static_cast<size_t>(t)]) c.push_back(v - node.center);
    } else {
      const size_t c0 = static_cast<size_t>(node.first);
      (*count)[i] = (*count)[c0] + (*count)[c0 + 1];
      for (size_t k = c0; k < c0 + 2; ++k) {
        const BvhNode& child = nodes[k];
        for (size_t j = 0; j < static_cast<size_t>(kSupportPoints); ++j)
          c.push_back(child.axes * Vec3(child.hull_x[j], child.hull_y[j], child.hull_z[j]) + child.center -
                      node.center);
        c_eps = std::max(c_eps, static_cast<double>(child.hull_eps));
      }
    }
    if ((*count)[i] > kSupportTriangles) {  // the box's corners
      c.clear();
      for (int k = 0; k < 8; ++k) {
        Vec3 p = Vec3::Zero();
        for (int d = 0; d < 3; ++d) p += ((k >> d) & 1 ? 1.0 : -1.0) * node.half[d] * node.axes.col(d);
        c.push_back(p);
      }
      c_eps = 0.0;
    }
    set_support_points(node, std::move(c), c_eps);
  }
}

double point_box_distance(const BvhNode& n, const Vec3& p) {
  const Vec3 q = n.axes.transpose() * (p - n.center);
  return (q.cwiseAbs() - n.half).cwiseMax(0.0).norm();
}

}  // namespace

Bvh::Bvh(const Mesh& mesh, const BvhOptions& options) : volume_(options.volume) {
  validate(mesh, "collision mesh");
  if (mesh.faces.empty()) throw InvalidInput("A collision hierarchy needs a mesh with at least one face.");
  if (options.leaf_size < 1) throw InvalidInput("BvhOptions::leaf_size must be at least 1.");
  const int n = mesh.num_faces();
  nodes_.reserve(static_cast<size_t>(2 * n));
  nodes_.emplace_back();
  Builder b{mesh, options.volume, options.split, options.leaf_size, {}, {}, nodes_, 0};
  b.order.resize(static_cast<size_t>(n));
  b.centroid.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    b.order[static_cast<size_t>(i)] = i;
    const Face& f = mesh.faces[static_cast<size_t>(i)];
    b.centroid[static_cast<size_t>(i)] =
        (mesh.positions[static_cast<size_t>(f[0])] + mesh.positions[static_cast<size_t>(f[1])] +
         mesh.positions[static_cast<size_t>(f[2])]) /
        3.0;
  }
  b.build(0, 0, n, 0);
  depth_ = b.max_depth;
  for (BvhNode& node : nodes_) {
    for (int k = 0; k < 3; ++k) {
      for (int j = 0; j < 3; ++j)
        node.axes_rows_f[static_cast<size_t>(k)][static_cast<size_t>(j)] =
            static_cast<float>(node.axes(k, j));
      node.half_f[static_cast<size_t>(k)] = static_cast<float>(node.half[k]);
    }
  }
  if (depth_ + 2 > kTraversalStackDepth / 2)
    throw InvalidInput("The collision hierarchy is too deep (" + std::to_string(depth_) + " levels).");
  triangles_.resize(static_cast<size_t>(n));
  face_ids_ = b.order;
  for (int i = 0; i < n; ++i) {
    const Face& f = mesh.faces[static_cast<size_t>(b.order[static_cast<size_t>(i)])];
    triangles_[static_cast<size_t>(i)] = {mesh.positions[static_cast<size_t>(f[0])],
                                          mesh.positions[static_cast<size_t>(f[1])],
                                          mesh.positions[static_cast<size_t>(f[2])]};
  }
  face_normals_.resize(static_cast<size_t>(n));
  for (size_t i = 0; i < triangles_.size(); ++i) {
    const Triangle& t = triangles_[i];
    const Vec3 normal = (t[1] - t[0]).cross(t[2] - t[0]);
    const double len = normal.norm();
    face_normals_[i] = len > 0.0 ? Vec3(normal / len) : Vec3::Zero();
  }
  std::vector<int> count;
  set_support_points(nodes_, triangles_, &count);
  vertices_ = mesh.positions;
  normals_ = pseudo_normals(mesh, b.order);
}

double signed_distance(const Bvh& bvh, const Vec3& p, Vec3* closest) {
  const auto nodes = bvh.nodes();
  const auto tris = bvh.triangles();
  double best2 = std::numeric_limits<double>::infinity();
  Vec3 best_q = Vec3::Zero();
  int best_tri = -1;
  TriangleFeature best_f = TriangleFeature::kFace;
  TraversalStack<int> stack;
  stack.push(0);
  while (!stack.empty()) {
    const int i = stack.pop();
    const BvhNode& node = nodes[static_cast<size_t>(i)];
    const double lb = point_box_distance(node, p);
    if (lb * lb >= best2) continue;
    if (node.leaf()) {
      for (int t = node.first; t < node.first + node.count; ++t) {
        TriangleFeature f;
        const Vec3 q = closest_point_on_triangle(p, tris[static_cast<size_t>(t)], &f);
        const double d2 = (q - p).squaredNorm();
        if (d2 < best2) {
          best2 = d2;
          best_q = q;
          best_tri = t;
          best_f = f;
        }
      }
      continue;
    }
    const double l0 = point_box_distance(nodes[static_cast<size_t>(node.first)], p);
    const double l1 = point_box_distance(nodes[static_cast<size_t>(node.first + 1)], p);
    if (l0 <= l1) {
      stack.push(node.first + 1);
      stack.push(node.first);
    } else {
      stack.push(node.first);
      stack.push(node.first + 1);
    }
  }
  if (closest) *closest = best_q;
  const double d = std::sqrt(best2);
  if (!bvh.closed() || best_tri < 0) return d;
  const TriangleNormals& tn = bvh.normals(best_tri);
  Vec3 n;
  switch (best_f) {
    case TriangleFeature::kVertex0:
      n = tn.vertex[0];
      break;
    case TriangleFeature::kVertex1:
      n = tn.vertex[1];
      break;
    case TriangleFeature::kVertex2:
      n = tn.vertex[2];
      break;
    case TriangleFeature::kEdge0:
      n = tn.edge[0];
      break;
    case TriangleFeature::kEdge1:
      n = tn.edge[1];
      break;
    case TriangleFeature::kEdge2:
      n = tn.edge[2];
      break;
    default:
      n = tn.face;
      break;
  }
  return (p - best_q).dot(n) < 0.0 ? -d : d;
}

}  // namespace orthoset
