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

  void build(int index, int begin, int end, int depth) {
    max_depth = std::max(max_depth, depth);
    BvhNode& node = nodes[static_cast<size_t>(index)];
    fit(node, begin, end);
    if (end - begin <= leaf_size) {
      node.first = begin;
      node.count = end - begin;
      return;
    }
    int axis = 0;
    node.half.maxCoeff(&axis);
    const Vec3 dir = node.axes.col(axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](int x, int y) {
      return centroid[static_cast<size_t>(x)].dot(dir) < centroid[static_cast<size_t>(y)].dot(dir);
    });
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
  Builder b{mesh, options.volume, options.leaf_size, {}, {}, nodes_, 0};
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
