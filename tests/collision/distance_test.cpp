#include "orthoset/collision/distance.hpp"

#include <gtest/gtest.h>

#include "collision_fixtures.hpp"
#include "orthoset/collision/box_pair.hpp"

namespace orthoset {
namespace {

// Compares distance() with FCL's on `n` random poses of B around pose_b; returns how many poses
// were separated.
int compare_with_fcl(const test::MeshPair& c, int n, double deg, double shift, unsigned seed) {
  const Bvh a(c.a), b(c.b);
  const Bvh b_aabb(c.b, {BoundingVolume::kAabb, 2});
  const auto fa = test::fcl_model(c.a), fb = test::fcl_model(c.b);
  const Vec3 center_b = test::mesh_center(c.b);
  std::mt19937 rng(seed);
  DistanceCache cache;
  int separated = 0;
  for (int k = 0; k < n; ++k) {
    const Pose pb = test::perturbed(rng, c.pose_b, center_b, deg, shift);
    const DistanceResult r = distance(a, Pose{}, b, pb);
    const bool fcl_hit = test::fcl_collide(*fa, Pose{}, *fb, pb);
    if (fcl_hit) {
      EXPECT_LE(r.distance, 1e-9) << c.name << " pose " << k << ": FCL finds an intersection";
      continue;
    }
    ++separated;
    const double ref = test::fcl_distance(*fa, Pose{}, *fb, pb);
    EXPECT_NEAR(r.distance, ref, 1e-7 + 1e-9 * ref) << c.name << " pose " << k;
    EXPECT_NEAR((r.point_a - r.point_b).norm(), r.distance, 1e-9);
    // The closest points lie on the surfaces.
    EXPECT_LE(signed_distance(a, r.point_a) * 0.0 + std::abs(signed_distance(a, r.point_a)), 1e-9);
    EXPECT_LE(std::abs(signed_distance(b, pb.inverse().apply(r.point_b))), 1e-9);
    // Another volume and the coherence cache give the same distance.
    EXPECT_NEAR(distance(a, Pose{}, b_aabb, pb).distance, r.distance, 1e-12);
    EXPECT_NEAR(distance(a, Pose{}, b, pb, {.tolerance = 0.0, .cache = &cache}).distance, r.distance, 1e-12);
    // The 4-lane SSE node bound (the default where the CPU has AVX2 is the 8-lane one).
    EXPECT_NEAR(distance(a, Pose{}, b, pb, {.lanes = NodeBoundLanes::kFour}).distance, r.distance, 1e-12);
    // With a tolerance the result is within it.
    const double approx = distance(a, Pose{}, b, pb, {.tolerance = 0.01}).distance;
    EXPECT_GE(approx, r.distance - 1e-12);
    EXPECT_LE(approx, r.distance + 0.01 + 1e-12);
  }
  return separated;
}

TEST(Distance, MatchesFclOnSyntheticTeeth) {
  test::MeshPair c{
      "synthetic", test::synthetic_tooth(3, Vec3(4, 5, 6)), test::synthetic_tooth(3, Vec3(5, 4, 6), 0.2), {}};
  c.pose_b.translation = Vec3(9.2, 0.0, 0.0);
  const int separated = compare_with_fcl(c, 600, 25.0, 1.5, 11);
  EXPECT_GT(separated, 100);
  EXPECT_LT(separated, 600);
}

TEST(Distance, MatchesFclOnRealToothPairs) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  const auto upper = test::scan_teeth("iosseg-007-upper");
  ASSERT_TRUE(upper.count(16) && upper.count(17) && upper.count(11) && upper.count(21));
  for (const auto& [x, y] : {std::pair{16, 17}, std::pair{11, 21}, std::pair{14, 15}}) {
    test::MeshPair c{std::to_string(x) + "-" + std::to_string(y), upper.at(x), upper.at(y), {}};
    const int separated = compare_with_fcl(c, 500, 6.0, 0.8, static_cast<unsigned>(x));
    EXPECT_GT(separated, 50) << c.name;
  }
}

// Smallest distance between the triangles under node x of A and node y of B (B mapped by rel).
double subtree_distance(const Bvh& a, int x, const Bvh& b, int y, const Pose& rel) {
  const BvhNode& nx = a.nodes()[static_cast<size_t>(x)];
  const BvhNode& ny = b.nodes()[static_cast<size_t>(y)];
  if (!nx.leaf())
    return std::min(subtree_distance(a, nx.first, b, y, rel), subtree_distance(a, nx.first + 1, b, y, rel));
  if (!ny.leaf())
    return std::min(subtree_distance(a, x, b, ny.first, rel), subtree_distance(a, x, b, ny.first + 1, rel));
  double d = std::numeric_limits<double>::infinity();
  for (int i = nx.first; i < nx.first + nx.count; ++i)
    for (int j = ny.first; j < ny.first + ny.count; ++j) {
      Vec3 p, q;
      d = std::min(
          d, triangle_distance(a.triangles()[static_cast<size_t>(i)],
                               detail::map_triangle(rel, b.triangles()[static_cast<size_t>(j)]), &p, &q));
    }
  return d;
}

// Two synthetic teeth 50 mm from their body origins (the float rounding of large coordinates), and a
// random node of either hierarchy, reached by a random walk of depth() - kLevels to depth() steps
// (shorter where it meets a leaf; the surface-area split's leaves lie at uneven depths, hence 8).
struct FarTeeth {
  static constexpr int kLevels = 8;
  Vec3 ca{50, -40, 30}, cb{-45, 35, 20};
  Bvh a{test::synthetic_tooth(3, Vec3(4, 5, 6), 0.12, ca)};
  Bvh b{test::synthetic_tooth(3, Vec3(5, 4, 6), 0.2, cb)};
  std::mt19937 rng;
  explicit FarTeeth(unsigned seed) : rng(seed) {}
  int random_node(const Bvh& h) {
    int k = 0;
    std::uniform_int_distribution<int> depth(std::max(2, h.depth() - kLevels), h.depth()), side(0, 1);
    for (int d = depth(rng); d > 0 && !h.nodes()[static_cast<size_t>(k)].leaf(); --d)
      k = h.nodes()[static_cast<size_t>(k)].first + side(rng);
    return k;
  }
  // f(rel, frame, x, y, nx, ny, pose, k) on 40 random node pairs at each of 100 random poses.
  template <class F>
  void for_node_pairs(F f) {
    for (int pose = 0; pose < 100; ++pose) {
      const Pose rel = test::random_pose_near(rng, ca, cb, 7.0);
      const detail::NodeBoundFrame frame(rel);
      for (int k = 0; k < 40; ++k) {
        const int x = random_node(a), y = random_node(b);
        f(rel, frame, x, y, a.nodes()[static_cast<size_t>(x)], b.nodes()[static_cast<size_t>(y)], pose, k);
      }
    }
  }
};

// The float node bound (SSE) stays below the true distance of the nodes' triangles, far from the
// body origins (50 mm: the float rounding of large coordinates), and within its margin of the double
// bound (same candidates: the sphere, the centre line and the 15 axes; measured gap ≤ 4e-3 mm, on
// near-parallel edge axes).
TEST(Distance, FloatNodeBoundIsALowerBoundNearTheDoubleOne) {
  FarTeeth teeth(7);
  const Bvh &a = teeth.a, &b = teeth.b;
  int close = 0;
  double worst_gap = 0.0;  // float bound minus double bound
  teeth.for_node_pairs([&](const Pose& rel, const detail::NodeBoundFrame& frame, int x, int y,
                           const BvhNode& nx, const BvhNode& ny, int pose, int /*k*/) {
    const double inf = std::numeric_limits<double>::infinity();
    const double f = detail::node_lower_bound_f(nx, ny, frame, inf);
    const double d = detail::node_lower_bound(nx, ny, rel, inf);
    const double exact = subtree_distance(a, x, b, y, rel);
    EXPECT_LE(f, exact) << "pose " << pose << " nodes " << x << ", " << y;
    // The margin is 7.6e-6 of the nodes' scale, divided by |L| on a near-parallel edge axis.
    EXPECT_NEAR(f, d, 5e-3) << "pose " << pose << " nodes " << x << ", " << y;
    worst_gap = std::max(worst_gap, std::abs(f - d));
    if (exact < 1.0) ++close;
  });
  EXPECT_GT(close, 40);  // near pairs, where the bound matters, were tried (36 within 0.5 mm)
  EXPECT_LT(worst_gap, 5e-3);
}

// Where the node bound is exact (two boxes, B's nearest corner straight over A's face), the float
// bound's margin is what keeps it from exceeding the distance by float rounding: without the margin
// (kNodeBoundMargin = 0) this fails.
// The support line (the nodes' support points along the centre line) stays below the nodes' true
// distance, far from the body origins, and is the tighter bound on a good share of the near pairs
// (where the boxes' corners stick out of curved patches).
TEST(Distance, SupportLineIsALowerBoundAndOftenTighterThanTheBoxes) {
  FarTeeth teeth(21);
  const Bvh &a = teeth.a, &b = teeth.b;
  int pairs = 0, near = 0, tighter = 0;
  teeth.for_node_pairs([&](const Pose& rel, const detail::NodeBoundFrame& frame, int x, int y,
                           const BvhNode& nx, const BvhNode& ny, int pose, int /*k*/) {
    const double inf = std::numeric_limits<double>::infinity();
    const Vec3 dc = rel.apply(ny.center) - nx.center;
    const double line = detail::support_line(nx, ny, rel, dc, dc.norm());
    const double exact = subtree_distance(a, x, b, y, rel);
    EXPECT_LE(line, exact + 1e-9) << "pose " << pose << " nodes " << x << ", " << y;
    EXPECT_LE(detail::distance_lower_bound_f(nx, ny, frame, inf), exact) << "pose " << pose;
    ++pairs;
    tighter += line > detail::node_lower_bound_f(nx, ny, frame, inf) + 1e-3;
    near += exact < 1.0;
  });
  EXPECT_GT(near, 40);
  EXPECT_GT(tighter, pairs / 10) << tighter << " of " << pairs;
}

TEST(Distance, FloatNodeBoundStaysBelowTheExactBoxDistance) {
  const Vec3 lo(50, -40, 30);
  const BvhOptions exact_box{BoundingVolume::kAabb, 64};  // root = leaf = the box itself
  const Bvh a(test::box(lo, lo + Vec3(2, 4, 6)), exact_box);
  const Bvh b(test::box(-lo - Vec3(1, 2, 3), -lo), exact_box);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> gap(0.01, 2.0);
  int tight = 0;
  for (int k = 0; k < 2000; ++k) {
    Pose rel;
    rel.rotation = test::random_rotation(rng);
    // B's corner nearest to A's +x face, then B moved so that it lies gap(rng) beyond the face centre.
    const BvhNode& rb = b.root();
    double best_x = std::numeric_limits<double>::infinity();
    Vec3 corner = Vec3::Zero();
    for (int c = 0; c < 8; ++c) {
      const Vec3 sign((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
      const Vec3 v = rel.rotation * (rb.center + rb.axes * rb.half.cwiseProduct(sign));
      if (v.x() < best_x) {
        best_x = v.x();
        corner = v;
      }
    }
    const double g = gap(rng);
    rel.translation = lo + Vec3(2.0 + g, 2.0, 3.0) - corner;
    const double exact = distance(a, Pose{}, b, rel).distance;
    const double f = detail::node_lower_bound_f(a.root(), b.root(), detail::NodeBoundFrame(rel),
                                                std::numeric_limits<double>::infinity());
    EXPECT_LE(f, exact) << "pose " << k;
    if (detail::wide_node_bound()) {  // the 8-lane bound (FMA: other rounding) keeps the same margin
      const std::array<double, 2> w =
          detail::node_lower_bounds2(a.root(), b.root(), a.root(), b.root(), detail::NodeBoundFrame(rel),
                                     std::numeric_limits<double>::infinity());
      EXPECT_LE(w[0], exact) << "pose " << k;
      EXPECT_EQ(w[0], w[1]);
    }
    if (exact - f < 1e-3) ++tight;
  }
  EXPECT_GT(tight, 1000);  // the bound is (nearly) exact on most poses: the margin is what is tested
}

// Extent [min, max] of the subtree's triangle vertices along `dir` (B's mapped by `pose`).
std::pair<double, double> subtree_extent(const Bvh& h, int node, const Pose& pose, const Vec3& dir) {
  const BvhNode& n = h.nodes()[static_cast<size_t>(node)];
  if (!n.leaf()) {
    const auto [l0, h0] = subtree_extent(h, n.first, pose, dir);
    const auto [l1, h1] = subtree_extent(h, n.first + 1, pose, dir);
    return {std::min(l0, l1), std::max(h0, h1)};
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = n.first; i < n.first + n.count; ++i)
    for (const Vec3& v : h.triangles()[static_cast<size_t>(i)]) {
      const double x = pose.apply(v).dot(dir);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  return {lo, hi};
}

// The time of contact's float node separations: along each returned direction (unit, A towards B)
// the two subtrees are really separated by at least the returned value (what the directional motion
// bound needs), and the values are near the double node_separations'.
TEST(Distance, FloatNodeSeparationsHoldAlongTheirDirections) {
  FarTeeth teeth(9);
  const Bvh &a = teeth.a, &b = teeth.b;
  const auto separation = [&](int x, int y, const Pose& rel, const Vec3& dir) {
    return subtree_extent(b, y, rel, dir).first - subtree_extent(a, x, Pose{}, dir).second;
  };
  int boxes = 0, edges_or_close = 0;
  teeth.for_node_pairs([&](const Pose& rel, const detail::NodeBoundFrame& frame, int x, int y,
                           const BvhNode& nx, const BvhNode& ny, int pose, int k) {
    const double floor = k % 4 == 0 ? 0.3 : 0.0;
    const detail::NodeSeparations f = detail::node_separations_f(nx, ny, frame, floor);
    const detail::NodeSeparations d = detail::node_separations(nx, ny, rel, floor);
    EXPECT_NEAR(f.line_dir.norm(), 1.0, 1e-12);
    // (line is clamped at 0, like node_separations': only a positive one is used)
    if (f.line > 0.0) {
      EXPECT_LE(f.line, separation(x, y, rel, f.line_dir)) << "pose " << pose;
    }
    EXPECT_NEAR(f.line, d.line, 5e-3);
    EXPECT_EQ(f.box == -std::numeric_limits<double>::infinity(),
              d.box == -std::numeric_limits<double>::infinity())
        << "pose " << pose << " f " << f.box << " d " << d.box;
    if (f.box > -std::numeric_limits<double>::infinity()) {
      ++boxes;
      EXPECT_GT(f.box, floor);
      EXPECT_NEAR(f.box_dir.norm(), 1.0, 1e-12);
      const double along = separation(x, y, rel, f.box_dir);
      EXPECT_LE(f.box, along) << "pose " << pose;
      EXPECT_NEAR(f.box, d.box, 5e-3) << "pose " << pose;
      if (along - f.box < 0.05) ++edges_or_close;
    }
  });
  EXPECT_GT(boxes, 500);
  EXPECT_GT(edges_or_close, 50);  // the separation along the axis is (nearly) the value: tight cases
}

// The 8-lane bounds (AVX2: two node pairs at once, with the support line) against the 4-lane ones
// (distance_lower_bound_f), pair by pair: the same
// lower bounds up to float rounding (and at least the 4-lane value where it stopped earlier), and
// below the nodes' true distance.
TEST(Distance, EightLaneNodeBoundsMatchTheFourLaneOnes) {
  if (!detail::wide_node_bound()) GTEST_SKIP() << "no AVX2 + FMA on this CPU";
  FarTeeth teeth(13);
  const Bvh &a = teeth.a, &b = teeth.b;
  int previous_x = 0, previous_y = 0, pairs = 0;
  teeth.for_node_pairs([&](const Pose& rel, const detail::NodeBoundFrame& frame, int x, int y,
                           const BvhNode& nx, const BvhNode& ny, int pose, int k) {
    // pair 1: the previous pair, or a sibling split (same A node / same B node) as in a search
    const int x1 = k % 3 == 0 ? x : previous_x, y1 = k % 3 == 1 ? y : previous_y;
    const BvhNode& mx = a.nodes()[static_cast<size_t>(x1)];
    const BvhNode& my = b.nodes()[static_cast<size_t>(y1)];
    for (const double enough : {std::numeric_limits<double>::infinity(), 0.5}) {
      const std::array<double, 2> w = detail::node_lower_bounds2(nx, ny, mx, my, frame, enough);
      const double n0 = detail::distance_lower_bound_f(nx, ny, frame, enough);
      const double n1 = detail::distance_lower_bound_f(mx, my, frame, enough);
      EXPECT_LE(w[0], subtree_distance(a, x, b, y, rel)) << "pose " << pose;
      EXPECT_LE(w[1], subtree_distance(a, x1, b, y1, rel)) << "pose " << pose;
      // up to rounding and the 8-lane support line's margin (the 4-lane one is in double)
      const auto margin = [&rel](const BvhNode& p, const BvhNode& q) {
        return 1e-4 + detail::kNodeBoundMargin *
                          ((rel.apply(q.center) - p.center).norm() + p.half.sum() + q.half.sum());
      };
      const double m0 = margin(nx, ny), m1 = margin(mx, my);
      if (enough > 1.0) {  // all stages ran in both: equal up to rounding
        EXPECT_NEAR(w[0], n0, m0) << "pose " << pose;
        EXPECT_NEAR(w[1], n1, m1) << "pose " << pose;
      } else {  // a stage may run for one pair because the other needed it
        EXPECT_GE(w[0], std::min(n0, enough) - m0) << "pose " << pose;
        EXPECT_GE(w[1], std::min(n1, enough) - m1) << "pose " << pose;
      }
    }
    for (const double floor : {0.0, 0.3}) {
      const std::array<detail::NodeSeparations, 2> w =
          detail::node_separations2(nx, ny, mx, my, frame, floor);
      const detail::NodeSeparations n[2] = {detail::node_separations_f(nx, ny, frame, floor),
                                            detail::node_separations_f(mx, my, frame, floor)};
      for (size_t i = 0; i < 2; ++i) {
        EXPECT_NEAR(w[i].line, n[i].line, 1e-4) << "pose " << pose;
        EXPECT_NEAR((w[i].line_dir - n[i].line_dir).norm(), 0.0, 1e-12);
        if (w[i].box > -std::numeric_limits<double>::infinity() &&
            n[i].box > -std::numeric_limits<double>::infinity()) {
          EXPECT_NEAR(w[i].box, n[i].box, 1e-4) << "pose " << pose;
          ++pairs;
        } else {  // only where both are near the floor may one of them find no axis above it
          EXPECT_LT(std::max(w[i].box, n[i].box), floor + 1e-4) << "pose " << pose;
        }
      }
    }
    previous_x = x;
    previous_y = y;
  });
  EXPECT_GT(pairs, 1000);
}

// The overlap search's keys (node_overlaps2, 8 lanes, and node_overlaps_f, 4): a pair called
// separated is (its subtrees' triangles are apart), the decision is the double box test's wherever
// that one is clear of the float margin, and the key is the sphere bound.
TEST(Distance, OverlapKeysSeparateOnlySeparatedNodes) {
  FarTeeth teeth(17);
  const Bvh &a = teeth.a, &b = teeth.b;
  int previous_x = 0, previous_y = 0, separated = 0, overlapping = 0;
  teeth.for_node_pairs([&](const Pose& rel, const detail::NodeBoundFrame& frame, int x, int y,
                           const BvhNode& nx, const BvhNode& ny, int pose, int k) {
    const int x1 = k % 3 == 0 ? x : previous_x, y1 = k % 3 == 1 ? y : previous_y;
    const BvhNode& mx = a.nodes()[static_cast<size_t>(x1)];
    const BvhNode& my = b.nodes()[static_cast<size_t>(y1)];
    const BvhNode* const na[2] = {&nx, &mx};
    const BvhNode* const nb[2] = {&ny, &my};
    const int ia[2] = {x, x1}, ib[2] = {y, y1};
    const detail::OverlapKeys four = detail::node_overlaps_f(nx, ny, mx, my, frame);
    const detail::OverlapKeys keys[2] = {
        four, detail::wide_node_bound() ? detail::node_overlaps2(nx, ny, mx, my, frame) : four};
    for (const detail::OverlapKeys& w : keys) {
      for (size_t i = 0; i < 2; ++i) {
        const double box = std::max(detail::node_lower_bound(*na[i], *nb[i], rel, 0.0),
                                    detail::box_separation(*na[i], *nb[i], rel, 0.0));
        if (w.separated[i]) {
          EXPECT_GT(subtree_distance(a, ia[i], b, ib[i], rel), 0.0) << "pose " << pose;
          ++separated;
        } else {
          ++overlapping;
        }
        if (std::abs(box) > 1e-3) {
          EXPECT_EQ(w.separated[i], box > 0.0) << "pose " << pose << " bound " << box;
        }
        EXPECT_NEAR(w.sphere[i], detail::sphere_separation(*na[i], *nb[i], rel), 1e-9);
      }
    }
    previous_x = x;
    previous_y = y;
  });
  EXPECT_GT(separated, 1000);
  EXPECT_GT(overlapping, 100);  // 174: the poses keep the teeth near, not in each other
}

TEST(Distance, FarApartAndTouchingBoxes) {
  const Bvh a(test::box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  const Bvh b(test::box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  Pose pb;
  pb.translation = Vec3(3.5, 0.25, 0);
  const DistanceResult r = distance(a, Pose{}, b, pb);
  EXPECT_NEAR(r.distance, 2.5, 1e-12);
  EXPECT_NEAR(r.point_a.x(), 1.0, 1e-12);
  EXPECT_NEAR(r.point_b.x(), 3.5, 1e-12);
  pb.translation = Vec3(1.0, 0.5, 0.5);
  EXPECT_EQ(distance(a, Pose{}, b, pb).distance, 0.0);
}

// A flat n x n grid of squares (two triangles each) over [0, size]^2 at z = 0.
Mesh flat_grid(int n, double size) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(size * i / n, size * j / n, 0.0);
  auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.faces.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

// Two parallel grids 1 mm apart: every overlapping node pair has a bound just below the distance, so
// the best-first search fills its heap (1024 pairs) and goes on depth first; the answer stays exact.
TEST(Distance, ParallelGridsOverflowTheHeap) {
  const Bvh a(flat_grid(60, 10.0)), b(flat_grid(60, 10.0));
  Pose pb;
  pb.translation = Vec3(0.05, 0.03, 1.0);
  const DistanceResult r = distance(a, Pose{}, b, pb);
  EXPECT_NEAR(r.distance, 1.0, 1e-12);
  EXPECT_NEAR(r.point_b.z() - r.point_a.z(), 1.0, 1e-12);
  EXPECT_GT(r.node_tests, 4 * 1024);  // many more pairs than the heap holds were bounded
  // A tolerance stops the search early, within it.
  const DistanceResult approx = distance(a, Pose{}, b, pb, {.tolerance = 0.01});
  EXPECT_GE(approx.distance, 1.0 - 1e-12);
  EXPECT_LE(approx.distance, 1.01);
  EXPECT_LT(approx.node_tests, r.node_tests / 10);
}

}  // namespace
}  // namespace orthoset
