#include "orthoset/segmentation/contact_refinement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "orthoset/segmentation/boundary_smoothing.hpp"

namespace orthoset {
namespace {

// Two crowns' surfaces meeting in a V-shaped crease along x = 0 (z = slope |x|), as a grid whose columns
// lie half an edge off the crease (no vertex on it), like the synthetic contacts.
struct Fold {
  Mesh mesh;
  int columns = 0, rows = 0;
  int at(int i, int j) const { return j * columns + i; }
  double x(int i) const { return mesh.positions[static_cast<size_t>(at(i, 0))].x(); }
};

Fold folded_grid(int columns, int rows, double edge, double slope) {
  Fold g;
  g.columns = columns;
  g.rows = rows;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      const double x = (i + 0.5 - columns / 2.0) * edge;
      g.mesh.positions.emplace_back(x, j * edge, slope * std::abs(x));
    }
  for (int j = 0; j + 1 < rows; ++j)
    for (int i = 0; i + 1 < columns; ++i) {
      g.mesh.faces.push_back({g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1)});
      g.mesh.faces.push_back({g.at(i, j), g.at(i + 1, j + 1), g.at(i, j + 1)});
    }
  return g;
}

// The crowns' labels by side of the crease: 1 where x < 0, 2 where x > 0.
std::vector<int> true_labels(const Fold& g) {
  std::vector<int> labels(g.mesh.positions.size());
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = g.mesh.positions[v].x() < 0 ? 1 : 2;
  return labels;
}

TEST(RefineContacts, AContactRowGivenToTheNeighbourGoesBackToItsOwnCrown) {
  for (const double slope : {1.0, 2.0}) {  // crease angles of 90 and about 53 degrees
    const Fold g = folded_grid(12, 12, 0.5, slope);
    const MeshTopology topo(g.mesh);
    const std::vector<int> truth = true_labels(g);
    // The row just on crown 2's side of the crease given to crown 1 (as the cut does at random).
    std::vector<int> labels = truth;
    for (int j = 0; j < g.rows; ++j) labels[static_cast<size_t>(g.at(g.columns / 2, j))] = 1;
    const std::vector<Seed> seeds{{g.at(0, g.rows / 2), 1}, {g.at(g.columns - 1, g.rows / 2), 2}};
    const int changed = refine_contacts(g.mesh, topo, seeds, labels);
    EXPECT_EQ(changed, g.rows) << slope;
    EXPECT_EQ(labels, truth) << slope;
    // Right labels stay right: the rule does not walk on into the other crown.
    EXPECT_EQ(refine_contacts(g.mesh, topo, seeds, labels), 0) << slope;
    EXPECT_EQ(labels, truth) << slope;
  }
}

TEST(RefineContacts, KeepsSeedsTheGumAndFlatContacts) {
  const Fold g = folded_grid(12, 12, 0.5, 1.0);
  const MeshTopology topo(g.mesh);
  std::vector<int> labels = true_labels(g);
  for (int j = 0; j < g.rows; ++j) labels[static_cast<size_t>(g.at(g.columns / 2, j))] = 1;
  // A seed of crown 1 on the wrong row keeps its label; so does every gum vertex (label 0) there.
  const int seeded = g.at(g.columns / 2, 3), gum = g.at(g.columns / 2, 8);
  labels[static_cast<size_t>(gum)] = 0;
  const std::vector<Seed> seeds{{seeded, 1}, {g.at(g.columns - 1, 0), 2}};
  refine_contacts(g.mesh, topo, seeds, labels);
  EXPECT_EQ(labels[static_cast<size_t>(seeded)], 1);
  EXPECT_EQ(labels[static_cast<size_t>(gum)], 0);
  // On a flat contact (no crease) the normals tell nothing, and on a shallow one (127 degrees) they differ
  // by less than the margin: no vertex changes.
  for (const double slope : {0.0, 0.5}) {
    const Fold flat = folded_grid(12, 12, 0.5, slope);
    std::vector<int> flat_labels = true_labels(flat);
    for (int j = 0; j < flat.rows; ++j) flat_labels[static_cast<size_t>(flat.at(flat.columns / 2, j))] = 1;
    EXPECT_EQ(refine_contacts(flat.mesh, MeshTopology(flat.mesh), {}, flat_labels), 0) << slope;
  }
  // margin < 0 turns it off.
  ContactOptions off;
  off.margin = -1;
  std::vector<int> again = true_labels(g);
  for (int j = 0; j < g.rows; ++j) again[static_cast<size_t>(g.at(g.columns / 2, j))] = 1;
  EXPECT_EQ(refine_contacts(g.mesh, topo, {}, again, off), 0);
}

// The row just on crown 2's side of the crease (x = +0.25 edge) given to crown 1, as the cut leaves it
// where the crease is narrower than an edge.
std::vector<int> one_row_off(const Fold& g) {
  std::vector<int> labels = true_labels(g);
  for (int j = 0; j < g.rows; ++j) labels[static_cast<size_t>(g.at(g.columns / 2, j))] = 1;
  return labels;
}

TEST(SettleContactsOnPlanes, AContactRowGivenToTheNeighbourGoesBackToThePlaneItLiesOn) {
  // Crease angles of 53 and 28 degrees (slopes 2 and 4: the two faces face each other, as between touching
  // crowns), on 0.3 mm edges like a 100k-vertex synthetic arch; either face orientation.
  for (const double slope : {2.0, 4.0})
    for (const bool flipped : {false, true}) {
      Fold g = folded_grid(30, 24, 0.1, slope);
      if (flipped)
        for (auto& f : g.mesh.faces) std::swap(f[1], f[2]);
      const MeshTopology topo(g.mesh);
      const std::vector<int> truth = true_labels(g);
      std::vector<int> labels = one_row_off(g);
      const std::vector<Seed> seeds{{g.at(0, g.rows / 2), 1}, {g.at(g.columns - 1, g.rows / 2), 2}};
      EXPECT_EQ(settle_contacts_on_planes(g.mesh, topo, seeds, labels), g.rows) << slope << flipped;
      EXPECT_EQ(labels, truth) << slope << flipped;
      // Right labels stay right: the rule does not walk on into the other crown.
      EXPECT_EQ(settle_contacts_on_planes(g.mesh, topo, seeds, labels), 0) << slope << flipped;
      EXPECT_EQ(labels, truth) << slope << flipped;
    }
}

TEST(SettleContactsOnPlanes, KeepsSeedsTheGumAndShallowContacts) {
  const Fold g = folded_grid(30, 24, 0.1, 2.0);
  const MeshTopology topo(g.mesh);
  std::vector<int> labels = one_row_off(g);
  const int seeded = g.at(g.columns / 2, 3), gum = g.at(g.columns / 2, 8);
  labels[static_cast<size_t>(gum)] = 0;
  const std::vector<Seed> seeds{{seeded, 1}, {g.at(g.columns - 1, 0), 2}};
  EXPECT_GT(settle_contacts_on_planes(g.mesh, topo, seeds, labels), 0);
  EXPECT_EQ(labels[static_cast<size_t>(seeded)], 1);
  EXPECT_EQ(labels[static_cast<size_t>(gum)], 0);
  // Where the faces do not face each other (a flat contact, or a notch of 127 degrees: cosine 0.6 > 0),
  // which plane a vertex lies on is not asked: no vertex changes.
  for (const double slope : {0.0, 0.5}) {
    const Fold shallow = folded_grid(30, 24, 0.1, slope);
    std::vector<int> shallow_labels = one_row_off(shallow);
    EXPECT_EQ(settle_contacts_on_planes(shallow.mesh, MeshTopology(shallow.mesh), {}, shallow_labels), 0)
        << slope;
    EXPECT_EQ(shallow_labels, one_row_off(shallow)) << slope;
  }
  // plane_radius 0 turns it off.
  ContactOptions off;
  off.plane_radius = 0;
  std::vector<int> again = one_row_off(g);
  EXPECT_EQ(settle_contacts_on_planes(g.mesh, topo, {}, again, off), 0);
}

// On a coarse mesh (a 0.65 mm grid folded at slope 2: 1.45 mm edges across the crease, 1.5 mm the median
// edge given) plane_radius (0.9 mm) holds no vertex off the contested rows, so the row given to crown 1
// stays; with the mesh's median edge the planes are fitted over plane_wide_rings edges (3 mm) and the row
// goes back, where both sides lie flat (RMS within plane_wide_flatness, 0.3 mm). Crown 2's side bumped by
// 1.5 mm vertically (rows alternately up and down: about 0.6 mm RMS along its normal) leaves the decision
// to the narrow fit again.
TEST(SettleContactsOnPlanes, AWiderFitDecidesWhereBothSidesLieFlat) {
  constexpr double kMedianEdge = 1.5;
  const ContactOptions options;
  for (const bool bumped : {false, true}) {
    Fold g = folded_grid(16, 16, 0.65, 2.0);
    if (bumped)
      for (int j = 0; j < g.rows; ++j)
        for (int i = g.columns / 2 + 2; i < g.columns; ++i)
          g.mesh.positions[static_cast<size_t>(g.at(i, j))].z() += j % 2 == 0 ? 1.5 : -1.5;
    const MeshTopology topo(g.mesh);
    const std::vector<Seed> seeds{{g.at(0, g.rows / 2), 1}, {g.at(g.columns - 1, g.rows / 2), 2}};
    std::vector<int> labels = one_row_off(g);
    EXPECT_EQ(settle_contacts_on_planes(g.mesh, topo, seeds, labels, options), 0) << bumped;  // no edge
    EXPECT_EQ(labels, one_row_off(g)) << bumped;
    const int changed =
        settle_contacts_on_planes(g.mesh, topo, seeds, labels, options, {}, nullptr, kMedianEdge);
    if (bumped) {
      EXPECT_EQ(changed, 0);
      EXPECT_EQ(labels, one_row_off(g));
    } else {
      // The rows at the grid's ends lack part of their ball; every inner row goes back, crown 1 keeps its
      // own.
      EXPECT_EQ(changed, g.rows - 2);
      for (int j = 1; j + 1 < g.rows; ++j) {
        EXPECT_EQ(labels[static_cast<size_t>(g.at(g.columns / 2, j))], 2) << j;
        EXPECT_EQ(labels[static_cast<size_t>(g.at(g.columns / 2 - 1, j))], 1) << j;
      }
    }
  }
  // plane_wide_flatness < 0 (or plane_wide_rings 0) turns the wide fit off.
  for (const auto& [rings, flatness] : {std::pair{2.0, -1.0}, std::pair{0.0, 0.2}}) {
    ContactOptions off;
    off.plane_wide_rings = rings;
    off.plane_wide_flatness = flatness;
    const Fold g = folded_grid(16, 16, 0.65, 2.0);
    std::vector<int> labels = one_row_off(g);
    EXPECT_EQ(
        settle_contacts_on_planes(g.mesh, MeshTopology(g.mesh), {}, labels, off, {}, nullptr, kMedianEdge),
        0);
  }
}

// settle_contacts_until_stable (boundary_smoothing.hpp) is this rule repeated; tested here with its grids.
TEST(SettleContactsUntilStable, AContactLineSeveralRowsOffGoesBackOnAFineMesh) {
  // 0.1 mm edges (under plane_fine_below): crown 1 holds the three columns next to the crease on crown 2's
  // side, as the cut leaves a flat contact point. One call moves the line one row; repeated, it settles on
  // the crease and stays there.
  for (const double slope : {2.0, 4.0}) {
    const Fold g = folded_grid(40, 24, 0.1, slope);
    const MeshTopology topo(g.mesh);
    const std::vector<int> truth = true_labels(g);
    std::vector<int> off = truth;
    for (int j = 0; j < g.rows; ++j)
      for (int i = g.columns / 2; i < g.columns / 2 + 3; ++i) off[static_cast<size_t>(g.at(i, j))] = 1;
    const std::vector<Seed> seeds{{g.at(0, g.rows / 2), 1}, {g.at(g.columns - 1, g.rows / 2), 2}};
    std::vector<int> once = off;
    settle_contacts_on_planes(g.mesh, topo, seeds, once);
    EXPECT_NE(once, truth) << slope;
    std::vector<int> labels = off;
    settle_contacts_until_stable(g.mesh, topo, seeds, labels, {}, median_edge_length(g.mesh));
    EXPECT_EQ(labels, truth) << slope;
    settle_contacts_until_stable(g.mesh, topo, seeds, labels, {}, median_edge_length(g.mesh));
    EXPECT_EQ(labels, truth) << slope;
    // plane_fine_below 0 (or a mesh as coarse as the labelled scans) gives the one call only.
    ContactOptions single;
    single.plane_fine_below = 0;
    std::vector<int> one = off;
    settle_contacts_until_stable(g.mesh, topo, seeds, one, single, median_edge_length(g.mesh));
    EXPECT_EQ(one, once) << slope;
  }
}

// A crown (1, x < 0) meeting the gingiva (0, x > 0) in the crease of a fold, with a neighbouring crown (2)
// on the crown's side of its top `papilla_rows` rows: the corner of a papilla between two crowns.
std::vector<int> crown_and_gum(const Fold& g, int papilla_rows) {
  std::vector<int> labels(g.mesh.positions.size());
  for (int j = 0; j < g.rows; ++j)
    for (int i = 0; i < g.columns; ++i)
      labels[static_cast<size_t>(g.at(i, j))] = g.x(i) > 0 ? 0 : j >= g.rows - papilla_rows ? 2 : 1;
  return labels;
}

// crown_and_gum with crown 1 holding the first `columns` columns on the gingiva's side (in the rows
// below the papilla), as the outline cut leaves the papilla's flank.
std::vector<int> gum_columns_taken(const Fold& g, int papilla_rows, int columns) {
  std::vector<int> labels = crown_and_gum(g, papilla_rows);
  for (int j = 0; j < g.rows - papilla_rows; ++j)
    for (int i = g.columns / 2; i < g.columns / 2 + columns; ++i) labels[static_cast<size_t>(g.at(i, j))] = 1;
  return labels;
}

TEST(ReleaseGumOnNormals, AGumRowTakenBesideAPapillaGoesBackToTheGum) {
  // 0.2 mm edges, a 3.2 x 2.4 mm patch: every vertex within gum_contact_distance (2.5 mm) of crown 2.
  // The taken row lies on the gingiva's face, its normal nearer the gingiva's than the crown's; the
  // crown's own last row (on the crown's face) stays. Either face orientation, crease 90 / 53 degrees.
  for (const double slope : {1.0, 2.0})
    for (const bool flipped : {false, true}) {
      Fold g = folded_grid(16, 12, 0.2, slope);
      if (flipped)
        for (auto& f : g.mesh.faces) std::swap(f[1], f[2]);
      const MeshTopology topo(g.mesh);
      const std::vector<int> truth = crown_and_gum(g, 2);
      std::vector<int> labels = gum_columns_taken(g, 2, 1);
      const std::vector<Seed> seeds{{g.at(0, 0), 1}, {g.at(0, g.rows - 1), 2}};
      const double edge = median_edge_length(g.mesh);
      EXPECT_EQ(release_gum_on_normals(g.mesh, topo, seeds, labels, {}, edge), g.rows - 2)
          << slope << flipped;
      EXPECT_EQ(labels, truth) << slope << flipped;
      // Right labels stay right: the rule does not walk on into the crown.
      EXPECT_EQ(release_gum_on_normals(g.mesh, topo, seeds, labels, {}, edge), 0) << slope << flipped;
      EXPECT_EQ(labels, truth) << slope << flipped;
    }
}

TEST(ReleaseGumOnNormals, ActsOnlyAtAPapillaAndKeepsSeeds) {
  const Fold g = folded_grid(16, 12, 0.2, 1.0);
  const MeshTopology topo(g.mesh);
  const double edge = median_edge_length(g.mesh);
  // No other crown within gum_contact_distance (a crown's labial or lingual margin): nothing changes.
  std::vector<int> lone = gum_columns_taken(g, 0, 1);
  EXPECT_EQ(release_gum_on_normals(g.mesh, topo, {}, lone, {}, edge), 0);
  EXPECT_EQ(lone, gum_columns_taken(g, 0, 1));
  // Beside the papilla a seed on the taken row keeps its label; the rest of the row goes.
  std::vector<int> labels = gum_columns_taken(g, 2, 1);
  const int seeded = g.at(g.columns / 2, 4);
  EXPECT_EQ(release_gum_on_normals(g.mesh, topo, std::vector<Seed>{{seeded, 1}}, labels, {}, edge),
            g.rows - 3);
  EXPECT_EQ(labels[static_cast<size_t>(seeded)], 1);
  // gum_radius 0 (or gum_contact_distance 0) turns it off.
  for (const bool radius : {true, false}) {
    ContactOptions off;
    (radius ? off.gum_radius : off.gum_contact_distance) = 0;
    std::vector<int> again = gum_columns_taken(g, 2, 1);
    EXPECT_EQ(release_gum_on_normals(g.mesh, topo, {}, again, off, edge), 0) << radius;
  }
}

TEST(SettleContactsUntilStable, RepeatsTheGumRuleUntilThePapillaFlankIsBack) {
  // Crown 1 holds two columns of the gingiva's side: one call gives back the outer one (on the gingiva's
  // face; of the inner one only where it touched the gingiva), the settling repeats it until the line is on
  // the crease, on any mesh it is called on.
  const Fold g = folded_grid(16, 12, 0.2, 1.0);
  const MeshTopology topo(g.mesh);
  const double edge = median_edge_length(g.mesh);
  const std::vector<int> truth = crown_and_gum(g, 2);
  std::vector<int> once = gum_columns_taken(g, 2, 2);
  EXPECT_GE(release_gum_on_normals(g.mesh, topo, {}, once, {}, edge), g.rows - 2);
  EXPECT_NE(once, truth);
  for (const double fine_below : {0.55, 0.0}) {
    ContactOptions options;
    options.plane_fine_below = fine_below;
    std::vector<int> labels = gum_columns_taken(g, 2, 2);
    settle_contacts_until_stable(g.mesh, topo, {}, labels, options, edge);
    EXPECT_EQ(labels, truth) << fine_below;
  }
  // gum_sweeps 1 gives the one call.
  ContactOptions single;
  single.gum_sweeps = 1;
  std::vector<int> one = gum_columns_taken(g, 2, 2);
  settle_contacts_until_stable(g.mesh, topo, {}, one, single, edge);
  EXPECT_EQ(one, once);
}

}  // namespace
}  // namespace orthoset
