#include "render/camera.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"

namespace orthoset {
namespace {

struct Pca {
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns, ascending variance
};

Pca weighted_pca(const std::vector<Vec3>& points, const std::vector<double>& weights) {
  Pca pca;
  double total = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    pca.mean += weights[i] * points[i];
    total += weights[i];
  }
  if (total <= 0.0) return pca;
  pca.mean /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 d = points[i] - pca.mean;
    cov += weights[i] * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov / total);
  pca.axes = solver.eigenvectors();
  return pca;
}

Vec3 project_out(const Vec3& v, const Vec3& axis) {
  return v - v.dot(axis) * axis;
}

bool is_tooth(int fdi) {
  const int q = fdi / 10, p = fdi % 10;
  return (q >= 1 && q <= 4 && p >= 1 && p <= 8) || (q >= 5 && q <= 8 && p >= 1 && p <= 5);
}

// Sign of the occlusal axis from the surface alone: +1 keeps `axis`, -1 turns it around.
double occlusal_sign_from_surface(const Mesh& mesh, const Vec3& axis) {
  Vec3 vector_area = Vec3::Zero();
  double area = 0.0, flat_plus = 0.0, flat_minus = 0.0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Face& t = mesh.faces[static_cast<size_t>(f)];
    const Vec3 n2 =
        (mesh.positions[static_cast<size_t>(t[1])] - mesh.positions[static_cast<size_t>(t[0])])
            .cross(mesh.positions[static_cast<size_t>(t[2])] - mesh.positions[static_cast<size_t>(t[0])]);
    const double a = 0.5 * n2.norm();
    if (a <= 0.0) continue;
    vector_area += 0.5 * n2;
    area += a;
    const double c = n2.dot(axis) / (2.0 * a);
    if (c > 0.97) flat_plus += a;
    if (c < -0.97) flat_minus += a;
  }
  if (area <= 0.0) return 1.0;
  const double open_signal = vector_area.dot(axis) / area;
  if (std::abs(open_signal) > 0.1) return open_signal > 0.0 ? 1.0 : -1.0;
  // Closed: the flat base faces away from the crowns.
  return flat_minus >= flat_plus ? 1.0 : -1.0;
}

// The dental arch seen along the occlusal axis is a U: the crown tips (the top band of the surface
// along `occlusal`) follow a parabola y = a x^2 + b x + c whose axis is antero-posterior and whose
// vertex is at the incisors. We fit it for axis directions every 2 degrees and keep the best fit; the
// sign of a says which end is the front. Any other direction fits badly (the U is not a function of
// its lateral coordinate there).
Vec3 anterior_from_crowns(const Mesh& mesh, const Vec3& occlusal, const Pca& pca) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& p : mesh.positions) {
    const double h = (p - pca.mean).dot(occlusal);
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  const Vec3 e1 = project_out(pca.axes.col(2), occlusal).normalized();
  const Vec3 e2 = occlusal.cross(e1).normalized();
  const double cut = hi - 0.35 * (hi - lo);
  const size_t stride = std::max<size_t>(1, mesh.positions.size() / 20000);
  std::vector<Eigen::Vector2d> pts;
  for (size_t i = 0; i < mesh.positions.size(); i += stride) {
    const Vec3 d = mesh.positions[i] - pca.mean;
    if (d.dot(occlusal) >= cut) pts.emplace_back(d.dot(e1), d.dot(e2));
  }
  if (pts.size() < 10) return e2;
  double best_rms = std::numeric_limits<double>::infinity();
  Eigen::Vector2d best_dir(0, 1);
  double best_a = -1.0;
  for (int deg = 0; deg < 180; deg += 2) {
    const double t = deg * 3.14159265358979323846 / 180.0;
    const Eigen::Vector2d dir(std::cos(t), std::sin(t)), lat(-std::sin(t), std::cos(t));
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d aty = Eigen::Vector3d::Zero();
    double yy = 0.0;
    for (const auto& q : pts) {
      const double x = q.dot(lat), y = q.dot(dir);
      const Eigen::Vector3d row(x * x, x, 1.0);
      ata += row * row.transpose();
      aty += row * y;
      yy += y * y;
    }
    const Eigen::Vector3d c = ata.ldlt().solve(aty);
    const double sse = std::max(yy - 2.0 * c.dot(aty) + c.dot(ata * c), 0.0);
    const double rms = std::sqrt(sse / static_cast<double>(pts.size()));
    if (rms < best_rms) {
      best_rms = rms;
      best_dir = dir;
      best_a = c[0];
    }
  }
  const Vec3 axis = best_dir.x() * e1 + best_dir.y() * e2;
  return best_a < 0.0 ? axis : Vec3(-axis);
}

}  // namespace

ArchFrame estimate_arch_frame(const Mesh& mesh, const ArchFrameOptions& options) {
  if (mesh.positions.empty() || mesh.faces.empty()) throw InvalidInput("Cannot frame an empty mesh.");
  const bool use_labels = !options.labels.empty();
  if (use_labels && options.labels.size() != mesh.positions.size()) {
    throw InvalidInput("The labels have " + std::to_string(options.labels.size()) +
                       " entries but the mesh has " + std::to_string(mesh.positions.size()) + " vertices.");
  }
  // Area-weighted face centroids: independent of how densely each part was sampled.
  std::vector<Vec3> centroids(mesh.faces.size());
  std::vector<double> areas(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    const Vec3& a = mesh.positions[static_cast<size_t>(t[0])];
    const Vec3& b = mesh.positions[static_cast<size_t>(t[1])];
    const Vec3& c = mesh.positions[static_cast<size_t>(t[2])];
    centroids[f] = (a + b + c) / 3.0;
    areas[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  const Pca pca = weighted_pca(centroids, areas);
  ArchFrame frame;
  frame.center = pca.mean;
  Vec3 occlusal = pca.axes.col(0);

  // Per-tooth centroids (vertex means) when labelled.
  std::map<int, std::pair<Vec3, int>> teeth;
  Vec3 gum_sum = Vec3::Zero();
  int gum_count = 0;
  if (use_labels) {
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const int l = options.labels[v];
      if (l == 0) {
        gum_sum += mesh.positions[v];
        ++gum_count;
      } else if (is_tooth(l)) {
        auto& [sum, count] = teeth[l];
        if (count == 0) sum = Vec3::Zero();
        sum += mesh.positions[v];
        ++count;
      }
    }
  }
  const bool labelled = teeth.size() >= 3;
  Jaw jaw = options.jaw;
  if (labelled) {
    std::vector<Vec3> tc;
    int upper = 0, lower = 0;
    Vec3 teeth_sum = Vec3::Zero();
    int teeth_count = 0;
    for (const auto& [fdi, sc] : teeth) {
      tc.push_back(sc.first / sc.second);
      teeth_sum += sc.first;
      teeth_count += sc.second;
      const int q = fdi / 10;
      ((q == 1 || q == 2 || q == 5 || q == 6) ? upper : lower) += 1;
    }
    if (jaw == Jaw::kUnknown) jaw = upper >= lower ? Jaw::kUpper : Jaw::kLower;
    const Pca tooth_plane = weighted_pca(tc, std::vector<double>(tc.size(), 1.0));
    occlusal = tooth_plane.axes.col(0);
    const Vec3 crowns = teeth_sum / teeth_count;
    const Vec3 reference = gum_count > 0 ? Vec3(gum_sum / gum_count) : pca.mean;
    if ((crowns - reference).dot(occlusal) < 0.0) occlusal = -occlusal;
  } else {
    occlusal *= occlusal_sign_from_surface(mesh, occlusal);
  }
  if (jaw == Jaw::kUnknown) jaw = Jaw::kUpper;
  if (options.flip_occlusal) occlusal = -occlusal;
  occlusal.normalize();

  Vec3 anterior = Vec3::Zero();
  Vec3 left = Vec3::Zero();
  if (labelled) {
    Vec3 front = Vec3::Zero(), back = Vec3::Zero(), lsum = Vec3::Zero(), rsum = Vec3::Zero();
    int nf = 0, nb = 0, nl = 0, nr = 0;
    for (const auto& [fdi, sc] : teeth) {
      const Vec3 c = sc.first / sc.second;
      const int q = fdi / 10, p = fdi % 10;
      if (p <= 2) {
        front += c;
        ++nf;
      } else if (p >= 4) {
        back += c;
        ++nb;
      }
      const bool is_left = q == 2 || q == 3 || q == 6 || q == 7;
      (is_left ? lsum : rsum) += c;
      (is_left ? nl : nr) += 1;
    }
    if (nf > 0 && nb > 0) anterior = project_out(front / nf - back / nb, occlusal);
    if (nl > 0 && nr > 0) left = project_out(lsum / nl - rsum / nr, occlusal);
  }
  const bool anterior_known = anterior.norm() > 1e-6;
  if (!anterior_known) anterior = anterior_from_crowns(mesh, occlusal, pca);
  anterior = project_out(anterior, occlusal).normalized();
  const Vec3 rule_left = jaw == Jaw::kUpper ? anterior.cross(occlusal) : occlusal.cross(anterior);
  if (left.norm() > 1e-6) {
    // The labels decide the side; keep the axis orthogonal.
    left = rule_left.dot(left) >= 0.0 ? rule_left : Vec3(-rule_left);
  } else {
    left = rule_left;
  }
  frame.occlusal = occlusal;
  frame.anterior = anterior;
  frame.left = left.normalized();
  frame.jaw = jaw;
  frame.from_labels = labelled;
  return frame;
}

DentalView parse_dental_view(const std::string& name) {
  if (name == "occlusal") return DentalView::kOcclusal;
  if (name == "frontal") return DentalView::kFrontal;
  if (name == "left") return DentalView::kLeft;
  if (name == "right") return DentalView::kRight;
  throw InvalidInput("Unknown view '" + name + "': use occlusal, frontal, left or right.");
}

std::string to_string(DentalView view) {
  switch (view) {
    case DentalView::kOcclusal:
      return "occlusal";
    case DentalView::kFrontal:
      return "frontal";
    case DentalView::kLeft:
      return "left";
    case DentalView::kRight:
      return "right";
  }
  return "occlusal";
}

Camera dental_camera(const ArchFrame& frame, DentalView view, const std::vector<const Mesh*>& meshes,
                     double aspect, const FitOptions& options) {
  const Vec3 superior = frame.jaw == Jaw::kLower ? frame.occlusal : Vec3(-frame.occlusal);
  Camera cam;
  switch (view) {
    case DentalView::kOcclusal:
      cam.forward = -frame.occlusal;
      cam.up = frame.anterior;
      break;
    case DentalView::kFrontal:
      cam.forward = -frame.anterior;
      cam.up = superior;
      break;
    case DentalView::kLeft:
      cam.forward = -frame.left;
      cam.up = superior;
      break;
    case DentalView::kRight:
      cam.forward = frame.left;
      cam.up = superior;
      break;
  }
  cam.forward.normalize();
  cam.up = project_out(cam.up, cam.forward).normalized();
  const Vec3 right = cam.right();
  // Bounds of the vertices in the camera's axes.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Mesh* m : meshes) {
    if (!m) continue;
    for (const Vec3& p : m->positions) {
      const Eigen::Vector3d q(p.dot(right), p.dot(cam.up), p.dot(cam.forward));
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  if (!(lo.array() <= hi.array()).all()) throw InvalidInput("Cannot frame a scene without vertices.");
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  cam.target = mid.x() * right + mid.y() * cam.up + mid.z() * cam.forward;
  const double half_w = 0.5 * (hi.x() - lo.x());
  const double half_h = 0.5 * (hi.y() - lo.y());
  const double fill = std::max(1.0 - 2.0 * options.margin, 0.1);
  cam.half_height = std::max({half_h, half_w / std::max(aspect, 1e-6), 1e-3}) / fill;
  const double half_depth = std::max(0.5 * (hi.z() - lo.z()), 1e-3);
  cam.eye_distance = 2.0 * half_depth + 10.0;
  cam.near_distance = cam.eye_distance - 1.05 * half_depth - 1.0;
  cam.far_distance = cam.eye_distance + 1.05 * half_depth + 1.0;
  return cam;
}

Vec3 project(const Camera& camera, const Viewport& viewport, const Vec3& p) {
  const Vec3 d = p - camera.target;
  const double aspect = static_cast<double>(viewport.width) / static_cast<double>(viewport.height);
  const double nx = d.dot(camera.right()) / (camera.half_height * aspect);  // -1..1
  const double ny = d.dot(camera.up) / camera.half_height;
  const double x = viewport.x + 0.5 * (nx + 1.0) * viewport.width;
  const double y = viewport.y + 0.5 * (1.0 - ny) * viewport.height;
  return {x, y, camera.eye_distance + d.dot(camera.forward)};
}

}  // namespace orthoset
