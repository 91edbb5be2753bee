#include "orthoset/segmentation/crown_shape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "orthoset/segmentation/region_growing.hpp"

namespace orthoset {
namespace {

double length(const Eigen::Matrix3d& m, const Vec3& e) {
  return std::sqrt(e.dot(m * e));
}

// Upper right premolars between a canine and a first molar, the arch along x, occlusal z.
TEST(CrownShape, PremolarsReachFartherAcrossTheArchThanAlongIt) {
  const std::vector<PlacedSeed> seeds{{{-7.5, 0, 0}, 13}, {{0, 0.5, 0}, 14}, {{7, 0, 0}, 15},
                                      {{15, 1, 0}, 16},   {{-3, 0, 0}, 0},   {{40, 0, 0}, 36}};
  const std::vector<Eigen::Matrix3d> m = crown_metrics(seeds, Vec3::UnitZ());
  ASSERT_EQ(m.size(), seeds.size());
  // 14 between 13 and 15: the axis is the line 13 -> 15 (x); across it lengths count width / depth.
  EXPECT_NEAR(length(m[1], Vec3::UnitX()), 1.0, 1e-12);
  EXPECT_NEAR(length(m[1], Vec3::UnitY()), typical_crown_width(14) / typical_crown_depth(14), 1e-12);
  EXPECT_NEAR(length(m[1], Vec3::UnitZ()), 1.0, 1e-12);  // occlusal heights count in full
  EXPECT_LT(typical_crown_width(14), typical_crown_depth(14));
  // 15 between 14 and 16: the line 14 -> 16, tilted a little; lengths along it still count in full.
  const Vec3 a = Vec3(15, 1, 0) - Vec3(0, 0.5, 0);
  EXPECT_NEAR(length(m[2], a.normalized()), 1.0, 1e-12);
  EXPECT_LT(length(m[2], Vec3::UnitZ().cross(a).normalized()), 0.8);
  // The ends of the row (13: no 12; 16: no 17), a seed with no number and a lower molar on its own keep
  // plain lengths.
  EXPECT_TRUE(m[0].isZero(0));
  EXPECT_TRUE(m[3].isZero(0));
  EXPECT_TRUE(m[4].isZero(0));
  EXPECT_TRUE(m[5].isZero(0));
}

TEST(CrownShape, RoundTeethAndLowerMolarsKeepPlainLengths) {
  // An upper central incisor is wider than deep, a lower first molar too.
  for (int fdi : {11, 21, 36, 46}) EXPECT_GE(typical_crown_width(fdi), typical_crown_depth(fdi)) << fdi;
  const std::vector<PlacedSeed> seeds{{{-8, 0, 0}, 12}, {{0, 0, 0}, 11}, {{8, 0, 0}, 21}, {{16, 0, 0}, 22}};
  const std::vector<Eigen::Matrix3d> m = crown_metrics(seeds, Vec3::UnitZ());
  EXPECT_TRUE(m[1].isZero(0));
  EXPECT_TRUE(m[2].isZero(0));
  EXPECT_EQ(typical_crown_width(0), 0.0);
  EXPECT_EQ(typical_crown_depth(59), 0.0);
}

// The flood honours a seed's metric: its free area and its size limit become ellipses.
TEST(CrownShape, TheFloodsFreeAreaAndSizeLimitFollowTheMetric) {
  // A flat 24 x 24 mm grid, 0.25 mm spacing, centred on the origin.
  Mesh m;
  const int k = 97;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) m.positions.push_back({-12 + 0.25 * i, -12 + 0.25 * j, 0});
  for (int j = 0; j + 1 < k; ++j)
    for (int i = 0; i + 1 < k; ++i) {
      const int a = j * k + i;
      m.faces.push_back({a, a + 1, a + k + 1});
      m.faces.push_back({a, a + k + 1, a + k});
    }
  const MeshTopology topo(m);
  const int centre = (k / 2) * k + k / 2;
  auto at = [&](double x, double y) {
    return static_cast<size_t>(std::lround((y + 12) / 0.25) * k + std::lround((x + 12) / 0.25));
  };
  Eigen::Matrix3d half_across = Eigen::Matrix3d::Identity();
  half_across(1, 1) = 0.25;  // lengths along y count half
  GrowingOptions o;
  o.size_slope = 0;
  // Free area: everything is a barrier; the seed floods at level 0 within its free radius only.
  {
    const std::vector<double> barrier(m.positions.size(), 1.0);
    Seed round{centre, 1, 100.0, 3.0}, shaped = round;
    shaped.metric = half_across;
    const GrowthState r = grow_regions(m, topo, barrier, std::vector<Seed>{round}, o);
    const GrowthState s = grow_regions(m, topo, barrier, std::vector<Seed>{shaped}, o);
    EXPECT_EQ(r.level[at(2.5, 0)], 0);
    EXPECT_EQ(r.level[at(0, 2.5)], 0);
    EXPECT_GT(r.level[at(0, 4)], 0);
    EXPECT_EQ(s.level[at(2.5, 0)], 0);
    EXPECT_GT(s.level[at(3.5, 0)], 0);  // along x as before
    EXPECT_EQ(s.level[at(0, 5.5)], 0);  // across, twice as far
    EXPECT_GT(s.level[at(0, 6.5)], 0);
  }
  // Size limit: no barrier; beyond its radius (3 mm, straight from the seed) the level rises.
  {
    const std::vector<double> barrier(m.positions.size(), 0.0);
    GrowingOptions so = o;
    so.size_slope = 1.0;
    Seed round{centre, 1, 3.0, 0.0}, shaped = round;
    shaped.metric = half_across;
    const GrowthState r = grow_regions(m, topo, barrier, std::vector<Seed>{round}, so);
    const GrowthState s = grow_regions(m, topo, barrier, std::vector<Seed>{shaped}, so);
    EXPECT_GT(r.level[at(0, 5)], 0);
    EXPECT_EQ(s.level[at(0, 5)], 0);
    EXPECT_GT(s.level[at(4, 0)], 0);
  }
}

// A numbered seed's cell: its scale is half its type's width; its rivals are the nearest seeded teeth of its
// arch on either side (the first seed of that number), each with its own scale; not the other jaw, not a
// seed with no number.
TEST(CrownShape, CellsAreTheSeededNeighboursAlongTheArch) {
  const std::vector<PlacedSeed> seeds{{{-7.5, 0, 0}, 13}, {{0, 0.5, 0}, 14}, {{7, 0, 0}, 15},
                                      {{8, 0, 0}, 15},    {{-3, 0, 0}, 0},   {{20, 0, 0}, 17},
                                      {{40, 0, 0}, 21},   {{40, 0, -9}, 31}};
  const std::vector<CrownCell> c = crown_cells(seeds);
  ASSERT_EQ(c.size(), seeds.size());
  auto rival_is = [&](size_t i, size_t side, int of) {
    const CellRival& r = c[i].rivals[side];
    if (of < 0) return r.scale == 0.0;
    return r.position == seeds[static_cast<size_t>(of)].position &&
           r.scale == 0.5 * typical_crown_width(seeds[static_cast<size_t>(of)].fdi);
  };
  EXPECT_EQ(c[1].scale, 0.5 * typical_crown_width(14));
  // From the patient's right to left: 17, 15, 14, 13, (12, 11 not seeded), 21.
  EXPECT_TRUE(rival_is(1, 0, 2));  // 14: the first seed of 15, and 13
  EXPECT_TRUE(rival_is(1, 1, 0));
  for (size_t i : {2, 3}) {  // both seeds of 15: 17 (16 has no seed) and 14
    EXPECT_TRUE(rival_is(i, 0, 5));
    EXPECT_TRUE(rival_is(i, 1, 1));
  }
  EXPECT_TRUE(rival_is(5, 0, -1));  // 17 ends the row
  EXPECT_TRUE(rival_is(5, 1, 2));
  EXPECT_TRUE(rival_is(0, 0, 1));  // 13: 14 and, across the unseeded incisors, 21
  EXPECT_TRUE(rival_is(0, 1, 6));
  EXPECT_TRUE(rival_is(6, 0, 0));
  EXPECT_TRUE(rival_is(6, 1, -1));
  EXPECT_TRUE(rival_is(7, 0, -1));  // the lower 31 has no seeded neighbour in its arch
  EXPECT_TRUE(rival_is(7, 1, -1));
  EXPECT_GT(c[7].scale, 0.0);
  // No number: no cell, and no rival of anyone.
  EXPECT_EQ(c[4].scale, 0.0);
  for (const CrownCell& cell : c)
    for (const CellRival& r : cell.rivals) EXPECT_NE(r.position, seeds[4].position);
}

// The flood honours a seed's cell: on a flat grid with no barrier but a groove ringing the neighbour's
// seed (1 mm round it), the tooth whose path is flat takes the neighbour's whole crown beyond the groove
// without cells; with them it stops at (1 + cell_margin) x the weighted midpoint and the neighbour, across
// its groove, keeps its side.
TEST(CrownShape, AToothKeepsToItsCellAgainstANeighbourBehindAGroove) {
  Mesh m;
  const int k = 97;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) m.positions.push_back({-12 + 0.25 * i, -12 + 0.25 * j, 0});
  for (int j = 0; j + 1 < k; ++j)
    for (int i = 0; i + 1 < k; ++i) {
      const int a = j * k + i;
      m.faces.push_back({a, a + 1, a + k + 1});
      m.faces.push_back({a, a + k + 1, a + k});
    }
  const MeshTopology topo(m);
  auto at = [&](double x, double y) {
    return static_cast<size_t>(std::lround((y + 12) / 0.25) * k + std::lround((x + 12) / 0.25));
  };
  const Vec3 pa(-4, 0, 0), pb(4, 0, 0);
  std::vector<double> barrier(m.positions.size(), 0.0);
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const double r = (m.positions[v] - pb).norm();
    if (r > 0.9 && r < 1.2) barrier[v] = 1.0;  // the groove round b's seed
  }
  GrowingOptions o;
  o.size_slope = 0;
  Seed a{static_cast<int>(at(-4, 0)), 1, 100.0, 0.5}, b{static_cast<int>(at(4, 0)), 2, 100.0, 0.5};
  const GrowthState plain = grow_regions(m, topo, barrier, std::vector<Seed>{a, b}, o);
  EXPECT_EQ(plain.labels[at(6, 0)], 1);  // a took b's crown beyond the groove
  EXPECT_EQ(plain.labels[at(4, 3)], 1);
  EXPECT_EQ(plain.labels[at(4, 0)], 2);
  a.cell_scale = 3.5, b.cell_scale = 3.5;
  a.rivals[1] = {pb, 3.5};
  b.rivals[0] = {pa, 3.5};
  const GrowthState cells = grow_regions(m, topo, barrier, std::vector<Seed>{a, b}, o);
  EXPECT_EQ(cells.labels[at(6, 0)], 2);
  EXPECT_EQ(cells.labels[at(4, 3)], 2);
  EXPECT_EQ(cells.labels[at(4, 0)], 2);
  // a keeps its own side and the slack: 1.5 x the length to b's seed.
  EXPECT_EQ(cells.labels[at(-8, 0)], 1);
  EXPECT_EQ(cells.labels[at(0.5, 0)], 1);
  EXPECT_EQ(cells.labels[at(-4, 8)], 1);
}

// A flat 24 x 24 mm grid, 0.25 mm spacing, centred on the origin (the occlusal plane z = 0).
struct Grid {
  Mesh mesh;
  static constexpr int k = 97;
  Grid() {
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i) mesh.positions.push_back({-12 + 0.25 * i, -12 + 0.25 * j, 0});
    for (int j = 0; j + 1 < k; ++j)
      for (int i = 0; i + 1 < k; ++i) {
        const int a = j * k + i;
        mesh.faces.push_back({a, a + 1, a + k + 1});
        mesh.faces.push_back({a, a + k + 1, a + k});
      }
  }
  int at(double x, double y) const {
    return static_cast<int>(std::lround((y + 12) / 0.25) * k + std::lround((x + 12) / 0.25));
  }
};

// An upper premolar's crown, the arch along x: a plateau of radius 3.5 mm round (0, 3) ringed by a groove,
// seeded 1.5 mm from its buccal edge (y = 1; free radius 0.5 mm). Its centre lies at the plateau's middle
// across the arch, on the seed's line across it (x stays); a lower premolar's too; other types (canines,
// lower molars), a seed with no neighbour in its arch
// and a seed at the middle already get none.
TEST(CrownShape, CrownCentresLieAtTheCoresMiddleAcrossTheArch) {
  const Grid g;
  const MeshTopology topo(g.mesh);
  std::vector<double> barrier(g.mesh.positions.size(), 0.0);
  const Vec3 middle(0, 3, 0);
  for (size_t v = 0; v < barrier.size(); ++v) {
    const double r = (g.mesh.positions[v] - middle).norm();
    if (r > 3.5 && r < 4.0) barrier[v] = 1.0;
  }
  const GrowingOptions o;
  auto centre_of = [&](int fdi, double x, double y, bool neighbours) {
    std::vector<PlacedSeed> placed{{g.mesh.positions[static_cast<size_t>(g.at(x, y))], fdi}};
    std::vector<Seed> seeds{{g.at(x, y), fdi, 5.0, 0.5}};
    if (neighbours) {
      placed.push_back({{-7, 0.5, 0}, fdi - 1});
      placed.push_back({{7, 0.5, 0}, fdi + 1});
    }
    return crown_centres(g.mesh, topo, barrier, seeds, placed, Vec3::UnitZ(), o)[0];
  };
  const int c = centre_of(14, 0, 1, true);
  ASSERT_GE(c, 0);
  const Vec3& p = g.mesh.positions[static_cast<size_t>(c)];
  EXPECT_NEAR(p.x(), 0.0, 1e-9);
  EXPECT_GT(p.y(), 2.3);  // the core: the plateau within 5 mm of the seed
  EXPECT_LT(p.y(), 3.5);
  // Off the middle along the arch too: the centre moves across only.
  const int off = centre_of(15, 1, 1, true);
  ASSERT_GE(off, 0);
  EXPECT_NEAR(g.mesh.positions[static_cast<size_t>(off)].x(), 1.0, 1e-9);
  EXPECT_GT(g.mesh.positions[static_cast<size_t>(off)].y(), 2.0);
  // A molar at the end of its row has one neighbour: still a centre.
  EXPECT_GE(centre_of(17, 0, 1, true), 0);
  // A lower premolar gets one as well (seg18e); canines, lower molars, no neighbour, no number: none.
  const int lower = centre_of(45, 0, 1, true);
  ASSERT_GE(lower, 0);
  EXPECT_GT(g.mesh.positions[static_cast<size_t>(lower)].y(), 2.3);
  EXPECT_EQ(centre_of(13, 0, 1, true), -1);
  EXPECT_EQ(centre_of(46, 0, 1, true), -1);
  EXPECT_EQ(centre_of(14, 0, 1, false), -1);
  EXPECT_EQ(centre_of(0, 0, 1, true), -1);
  // A seed at the plateau's middle stays the only origin (or one a vertex away).
  const int mid = centre_of(14, 0, 3, true);
  if (mid >= 0) {
    EXPECT_LT((g.mesh.positions[static_cast<size_t>(mid)] - middle).norm(), 0.3);
  }
  EXPECT_TRUE(centres_crown(14) && centres_crown(28) && !centres_crown(13) && !centres_crown(36));
  EXPECT_TRUE(centres_crown(34) && centres_crown(45) && !centres_crown(33) && !centres_crown(46));
}

// The incremental form: with a CrownCentreState kept between calls, every call gives crown_centres' result
// from scratch, through seed moves (the moved seed's and its neighbours' directions across the arch change),
// a seed added, a barrier change near one seed (listed in the state) and one far from all.
TEST(CrownShape, CrownCentresFromAStateEqualThoseFromScratch) {
  const Grid g;
  const MeshTopology topo(g.mesh);
  std::vector<double> barrier(g.mesh.positions.size(), 0.0);
  // Two plateaus ringed by grooves, at x = -5 and x = 5, both 3 mm across the arch from the seeds' line.
  for (size_t v = 0; v < barrier.size(); ++v)
    for (const double x : {-5.0, 5.0}) {
      const double r = (g.mesh.positions[v] - Vec3(x, 3, 0)).norm();
      if (r > 3.0 && r < 3.5) barrier[v] = 1.0;
    }
  const GrowingOptions o;
  struct Tooth {
    double x, y;
    int fdi;
  };
  std::vector<Tooth> teeth{{-10, 1, 13}, {-5, 1, 14}, {5, 1, 15}, {10, 1, 16}};
  auto centres = [&](CrownCentreState* state) {
    std::vector<PlacedSeed> placed;
    std::vector<Seed> seeds;
    for (const auto& [x, y, fdi] : teeth) {
      const int v = g.at(x, y);
      placed.push_back({g.mesh.positions[static_cast<size_t>(v)], fdi});
      seeds.push_back({v, fdi, 4.5, 0.5});
    }
    return state ? crown_centres(g.mesh, topo, barrier, seeds, placed, Vec3::UnitZ(), o, {}, *state)
                 : crown_centres(g.mesh, topo, barrier, seeds, placed, Vec3::UnitZ(), o);
  };
  CrownCentreState state;
  int found = 0;
  auto check = [&](const char* what) {
    const std::vector<int> now = centres(&state);
    EXPECT_EQ(now, centres(nullptr)) << what;
    EXPECT_TRUE(state.barrier_changed.empty());
    for (int c : now) found += c >= 0 ? 1 : 0;
  };
  check("first call");
  check("nothing changed");
  // The seeds carry no metric: the direction across the arch is all that a neighbour's move changes.
  teeth[1].x = -4.5;  // 14 moved (along its line): its own centre is found again
  check("14 moved");
  teeth[1].x = -5;
  check("14 moved back");
  teeth[3].y = 4;  // 16 moved off the line: 15's direction across turns
  check("16 moved");
  teeth[0].y = -2;  // 13 moved off the line: 14's direction across turns
  check("13 moved");
  teeth.insert(teeth.begin() + 2, {0.5, 1, 24});  // another arch's number: no neighbour of these
  check("a seed added");
  // A groove painted across 15's plateau (within its size limit), listed: its core ends there, its centre
  // moves.
  const std::vector<int> before = centres(&state);
  std::vector<int> changed;
  for (double x = 1.5; x <= 8.5; x += 0.25) changed.push_back(g.at(x, 3));
  for (int v : changed) barrier[static_cast<size_t>(v)] = o.painted_wall;
  state.barrier_changed = changed;
  check("a painted groove on 15");
  EXPECT_NE(centres(&state), before);
  // A change far from every seed, listed: nothing to find again, the same result.
  barrier[static_cast<size_t>(g.at(-11, -11))] = 2.0;
  state.barrier_changed.push_back(g.at(-11, -11));
  check("a change far away");
  state.all_changed = true;
  check("all changed");
  EXPECT_GE(found, 10);  // 14 and 15 have centres in most calls
}

// The flood starts from a seed's centre vertex too, with the seed's label and radii measured from there:
// with no barrier and a size limit of 2 mm the level 4.5 mm from the seed rises, 1.5 mm from its centre
// it does not.
TEST(CrownShape, TheFloodAlsoStartsAtTheCentreVertex) {
  const Grid g;
  const MeshTopology topo(g.mesh);
  const std::vector<double> barrier(g.mesh.positions.size(), 0.0);
  GrowingOptions o;
  o.size_slope = 1.0;
  Seed seed{g.at(0, 0), 14, 2.0, 0.0};
  const GrowthState plain = grow_regions(g.mesh, topo, barrier, std::vector<Seed>{seed}, o);
  Seed centred = seed;
  centred.centre_vertex = g.at(0, 3);
  EXPECT_FALSE(same_growth(seed, centred));
  const GrowthState twin = grow_regions(g.mesh, topo, barrier, std::vector<Seed>{centred}, o);
  const auto far = static_cast<size_t>(g.at(0, 4.5));
  EXPECT_GT(plain.level[far], 0);
  EXPECT_EQ(twin.level[far], 0);
  EXPECT_EQ(twin.labels[far], 14);
  EXPECT_EQ(twin.origin[far], g.at(0, 3));
  EXPECT_EQ(twin.labels[static_cast<size_t>(g.at(0, 3))], 14);
  EXPECT_EQ(twin.origin[static_cast<size_t>(g.at(0, 0))], g.at(0, 0));
  Seed out_of_range = seed;
  out_of_range.centre_vertex = static_cast<int>(g.mesh.positions.size());
  EXPECT_ANY_THROW(grow_regions(g.mesh, topo, barrier, std::vector<Seed>{out_of_range}, o));
}

}  // namespace
}  // namespace orthoset
