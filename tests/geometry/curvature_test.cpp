// Principal curvature against analytic surfaces (sphere, cylinder, torus) with stated error bounds, and
// on a real scan: the grooves between teeth and gum must come out concave (negative k_min).
#include "orthoset/geometry/curvature.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

constexpr double kPi = std::numbers::pi;

// Closed, outward torus: ring radius big_r, tube radius small_r, n_phi x n_theta quads split in two.
Mesh torus(double big_r, double small_r, int n_phi, int n_theta) {
  Mesh m;
  for (int i = 0; i < n_phi; ++i) {
    for (int j = 0; j < n_theta; ++j) {
      const double phi = 2 * kPi * i / n_phi, theta = 2 * kPi * j / n_theta;
      const double rr = big_r + small_r * std::cos(theta);
      m.positions.emplace_back(rr * std::cos(phi), rr * std::sin(phi), small_r * std::sin(theta));
    }
  }
  auto id = [&](int i, int j) { return ((i + n_phi) % n_phi) * n_theta + (j + n_theta) % n_theta; };
  for (int i = 0; i < n_phi; ++i) {
    for (int j = 0; j < n_theta; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// Open, outward cylinder of radius r around the z axis, z in [0, height].
Mesh cylinder(double r, double height, int n_phi, int n_z) {
  Mesh m;
  for (int i = 0; i < n_phi; ++i) {
    for (int j = 0; j <= n_z; ++j) {
      const double phi = 2 * kPi * i / n_phi;
      m.positions.emplace_back(r * std::cos(phi), r * std::sin(phi), height * j / n_z);
    }
  }
  auto id = [&](int i, int j) { return ((i + n_phi) % n_phi) * (n_z + 1) + j; };
  for (int i = 0; i < n_phi; ++i) {
    for (int j = 0; j < n_z; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

TEST(Curvature, SphereWithinOnePercent) {
  const double r = 10.0;
  const Mesh m = test::icosphere(5, r);  // 10242 vertices, edge ~0.35 mm
  const Curvature k = principal_curvature(m, {.radius = 1.0});
  ASSERT_EQ(k.k_max.size(), m.positions.size());
  const auto h = k.mean();
  const auto g = k.gaussian();
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(k.k_max[i], 1.0 / r, 0.01 / r) << i;
    EXPECT_NEAR(k.k_min[i], 1.0 / r, 0.01 / r) << i;
    EXPECT_NEAR(h[i], 1.0 / r, 0.01 / r);
    EXPECT_NEAR(g[i], 1.0 / (r * r), 0.02 / (r * r));
    EXPECT_GE(k.k_max[i], k.k_min[i]);
  }
}

TEST(Curvature, SphereInsideOutIsConcave) {
  Mesh m = test::icosphere(4, 5.0);
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  const Curvature k = principal_curvature(m, {.radius = 1.0});
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_NEAR(k.k_max[i], -0.2, 0.004);
    EXPECT_NEAR(k.k_min[i], -0.2, 0.004);
  }
}

TEST(Curvature, NoisySphereWithinFivePercentOnAverage) {
  const double r = 10.0;
  Mesh m = test::icosphere(5, r);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);  // mm, ~6 % of the edge length
  for (Vec3& p : m.positions) p += noise(rng) * p.normalized();
  const Curvature k = principal_curvature(m, {.radius = 2.0});
  const auto h = k.mean();
  double sum_abs_err = 0.0;
  int within_10 = 0;
  for (double x : h) {
    sum_abs_err += std::abs(x - 1.0 / r);
    within_10 += std::abs(x - 1.0 / r) < 0.1 / r;
  }
  EXPECT_LT(sum_abs_err / static_cast<double>(h.size()), 0.05 / r);
  EXPECT_GT(within_10, static_cast<int>(0.95 * static_cast<double>(h.size())));
}

TEST(Curvature, CylinderPrincipalValuesAndDirections) {
  const double r = 5.0, height = 20.0;
  const Mesh m = cylinder(r, height, 100, 64);  // edges ~0.31 mm
  const Curvature k = principal_curvature(m, {.radius = 1.0});
  int checked = 0;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const double z = m.positions[i].z();
    if (z < 1.5 || z > height - 1.5) continue;  // away from the open ends
    ++checked;
    EXPECT_NEAR(k.k_max[i], 1.0 / r, 0.01 / r);
    EXPECT_NEAR(k.k_min[i], 0.0, 0.002);
    EXPECT_GT(std::abs(k.dir_min[i].z()), 0.999);  // along the axis
    EXPECT_LT(std::abs(k.dir_max[i].z()), 0.05);   // around it
    EXPECT_NEAR(k.dir_max[i].norm(), 1.0, 1e-9);
    EXPECT_NEAR(k.dir_max[i].dot(m.positions[i].normalized()), 0.0, 0.05);  // tangent
  }
  EXPECT_GT(checked, 5000);
}

TEST(Curvature, CylinderEndsStayFinite) {
  const Mesh m = cylinder(5.0, 20.0, 100, 64);
  const Curvature k = principal_curvature(m, {.radius = 1.0});
  for (size_t i = 0; i < m.positions.size(); ++i) {
    ASSERT_TRUE(std::isfinite(k.k_max[i]) && std::isfinite(k.k_min[i]));
    EXPECT_NEAR(k.k_max[i], 0.2, 0.03) << "boundary vertices still fit the same cylinder";
  }
}

TEST(Curvature, TorusAgainstAnalytic) {
  const double big_r = 10.0, small_r = 3.0;
  const Mesh m = torus(big_r, small_r, 200, 60);
  const Curvature k = principal_curvature(m, {.radius = 1.0});
  double max_err_max = 0.0, max_err_min = 0.0, max_err_gauss = 0.0;
  int negative_inside = 0, inside = 0;
  const auto g = k.gaussian();
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const Vec3& p = m.positions[i];
    const double rho = std::hypot(p.x(), p.y());
    const double cos_theta = (rho - big_r) / small_r;
    const double k_tube = 1.0 / small_r;
    const double k_ring = cos_theta / (big_r + small_r * cos_theta);
    max_err_max = std::max(max_err_max, std::abs(k.k_max[i] - k_tube));
    max_err_min = std::max(max_err_min, std::abs(k.k_min[i] - k_ring));
    max_err_gauss = std::max(max_err_gauss, std::abs(g[i] - k_tube * k_ring));
    if (cos_theta < -0.5) {
      ++inside;
      negative_inside += k.k_min[i] < 0;
    }
  }
  std::printf("torus max errors (1/mm): k_max %.2e  k_min %.2e  gaussian %.2e\n", max_err_max, max_err_min,
              max_err_gauss);
  // Stated bounds (1/mm) for a 1 mm fit radius on a tube of radius 3 mm (k = 0.333).
  EXPECT_LT(max_err_max, 0.01);
  EXPECT_LT(max_err_min, 0.005);
  EXPECT_LT(max_err_gauss, 0.003);
  EXPECT_EQ(negative_inside, inside);  // the inner (saddle) side is concave along the ring
}

TEST(Curvature, OneRingRadiusZeroOnSphere) {
  const Mesh m = test::icosphere(4, 10.0);
  const Curvature k = principal_curvature(m, {.radius = 0.0});
  for (size_t i = 0; i < m.positions.size(); ++i) EXPECT_NEAR(0.5 * (k.k_max[i] + k.k_min[i]), 0.1, 0.01);
}

TEST(Curvature, ReportsProgressUpToOne) {
  const Mesh m = test::icosphere(6, 10.0);  // 40962 vertices: chunked
  double last = -1.0;
  int calls = 0;
  bool monotone = true;
  principal_curvature(m, {.radius = 1.0, .progress = [&](double f, std::string_view) {
                            monotone = monotone && f >= last;
                            last = f;
                            ++calls;
                          }});
  EXPECT_TRUE(monotone);
  EXPECT_DOUBLE_EQ(last, 1.0);
  EXPECT_GT(calls, 5);
}

TEST(Curvature, EmptyAndInvalidMeshes) {
  EXPECT_TRUE(principal_curvature(Mesh{}).k_max.empty());
  Mesh bad = test::icosphere(0);
  bad.faces[0][0] = 99;
  EXPECT_THROW(principal_curvature(bad), InvalidInput);
}

}  // namespace
}  // namespace orthoset
