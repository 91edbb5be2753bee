#include "orthoset/mesh/topology.hpp"

#include <algorithm>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(Topology, IcosphereIsWatertightWithEulerCharacteristicTwo) {
  const Mesh m = test::icosphere(2);
  const MeshTopology topo(m);
  EXPECT_EQ(m.num_vertices() - topo.num_edges() + m.num_faces(), 2);
  const ManifoldReport r = manifold_report(m, topo);
  EXPECT_TRUE(r.is_watertight());
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.boundary_loops, 0);
  for (int v = 0; v < m.num_vertices(); ++v) {
    EXPECT_GE(topo.vertex_neighbors(v).size(), 5u);
    EXPECT_FALSE(topo.is_boundary_vertex(v));
  }
}

TEST(Topology, RemovingFacesMakesOneBoundaryLoopFollowingOrientation) {
  Mesh m = test::icosphere(1);
  // Remove all faces around vertex 0: one hole whose loop is the one-ring of vertex 0.
  const MeshTopology before(m);
  const auto ring = before.vertex_neighbors(0);
  const std::vector<int> ring_copy(ring.begin(), ring.end());
  std::erase_if(m.faces, [](const Face& f) { return f[0] == 0 || f[1] == 0 || f[2] == 0; });
  const MeshTopology topo(m);
  const auto loops = boundary_loops(m, topo);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), ring_copy.size());
  const ManifoldReport r = manifold_report(m, topo);
  EXPECT_FALSE(r.is_closed());
  EXPECT_TRUE(r.is_manifold());
  EXPECT_TRUE(r.is_oriented());
  EXPECT_EQ(r.isolated_vertices, 1);
  // Loop orientation follows the faces: each consecutive pair is a directed edge of some face.
  for (size_t i = 0; i < loops[0].size(); ++i) {
    const int a = loops[0][i], b = loops[0][(i + 1) % loops[0].size()];
    bool found = false;
    for (const Face& f : m.faces) {
      for (int k = 0; k < 3; ++k)
        found |= f[static_cast<size_t>(k)] == a && f[static_cast<size_t>((k + 1) % 3)] == b;
    }
    EXPECT_TRUE(found) << a << "->" << b;
  }
}

TEST(Topology, DetectsNonManifoldEdgeFlippedFaceAndComponents) {
  Mesh m = test::box({0, 0, 0}, {1, 1, 1});
  Mesh other = test::box({3, 0, 0}, {4, 1, 1});
  const int off = m.num_vertices();
  for (const auto& p : other.positions) m.positions.push_back(p);
  for (const auto& f : other.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  EXPECT_EQ(manifold_report(m).components, 2);
  EXPECT_TRUE(manifold_report(m).is_watertight());
  std::swap(m.faces[0][1], m.faces[0][2]);  // flip one face
  EXPECT_EQ(manifold_report(m).inconsistent_edges, 3);
  std::swap(m.faces[0][1], m.faces[0][2]);
  m.positions.emplace_back(0.5, -1, 0.5);
  m.faces.push_back({0, 1, m.num_vertices() - 1});  // a third face on edge 0-1
  EXPECT_EQ(manifold_report(m).non_manifold_edges, 1);
}

// The contract the segmentation's floods rely on for their order: edges numbered by (smaller, larger)
// vertex, each edge's faces ascending, neighbours ascending, every vertex's faces ascending; on a mesh with
// a hole, a non-manifold edge and degenerate faces (a repeated vertex), the faces in shuffled order.
TEST(Topology, ArraysAreInTheirDocumentedOrderOnAnIrregularMesh) {
  Mesh m = test::icosphere(2);
  std::erase_if(m.faces, [](const Face& f) { return f[0] == 3 || f[1] == 3 || f[2] == 3; });
  m.positions.emplace_back(2.0, 0.0, 0.0);
  const int extra = m.num_vertices() - 1;
  m.faces.push_back({m.faces[0][0], m.faces[0][1], extra});  // a third face on one edge
  m.faces.push_back({5, 5, 7});                              // degenerate faces
  m.faces.push_back({8, 9, 8});
  for (size_t i = 0; i + 1 < m.faces.size(); i += 2)  // a fixed shuffle
    std::swap(m.faces[i], m.faces[(i * 7919) % m.faces.size()]);
  const MeshTopology topo(m);
  // Edges: exactly the distinct (min, max) pairs of the faces' sides, in ascending order.
  std::vector<std::array<int, 2>> sides;
  for (const Face& f : m.faces)
    for (size_t k = 0; k < 3; ++k)
      sides.push_back({std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])});
  std::sort(sides.begin(), sides.end());
  sides.erase(std::unique(sides.begin(), sides.end()), sides.end());
  ASSERT_EQ(topo.num_edges(), static_cast<int>(sides.size()));
  for (int e = 0; e < topo.num_edges(); ++e) {
    EXPECT_EQ(topo.edge_vertices(e), sides[static_cast<size_t>(e)]);
    const auto faces = topo.edge_faces(e);
    EXPECT_TRUE(std::is_sorted(faces.begin(), faces.end()));
    for (int f : faces) {  // each listed face has this side, at the corner face_edge names
      bool found = false;
      for (int k = 0; k < 3; ++k) found = found || topo.face_edge(f, k) == e;
      EXPECT_TRUE(found);
    }
  }
  for (int f = 0; f < topo.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.faces[static_cast<size_t>(f)][static_cast<size_t>(k)];
      const int b = m.faces[static_cast<size_t>(f)][static_cast<size_t>((k + 1) % 3)];
      EXPECT_EQ(topo.edge_vertices(topo.face_edge(f, k)), (std::array{std::min(a, b), std::max(a, b)}));
    }
  int boundary = 0;
  for (int v = 0; v < topo.num_vertices(); ++v) {
    const auto nb = topo.vertex_neighbors(v);
    EXPECT_TRUE(std::is_sorted(nb.begin(), nb.end()));
    const auto vf = topo.vertex_faces(v);
    EXPECT_TRUE(std::is_sorted(vf.begin(), vf.end()));
    // Neighbours: the other ends of v's edges (v itself once per end of an edge (v, v)).
    std::vector<int> ends;
    bool on_border = false;
    for (int e = 0; e < topo.num_edges(); ++e) {
      const auto [a, b] = topo.edge_vertices(e);
      if (a == v) ends.push_back(b);
      if (b == v) ends.push_back(a);
      on_border = on_border || ((a == v || b == v) && topo.is_boundary_edge(e));
    }
    std::sort(ends.begin(), ends.end());
    EXPECT_TRUE(std::equal(nb.begin(), nb.end(), ends.begin(), ends.end())) << v;
    EXPECT_EQ(topo.is_boundary_vertex(v), on_border) << v;
    boundary += on_border;
  }
  EXPECT_GT(boundary, 0);
}

TEST(Measures, BoxAndSphereAreaVolume) {
  const Mesh b = test::box({1, 2, 3}, {3, 5, 7});
  EXPECT_NEAR(surface_area(b), 2 * (2 * 3 + 3 * 4 + 2 * 4), 1e-12);
  EXPECT_NEAR(enclosed_volume(b), 24.0, 1e-12);
  EXPECT_EQ(bounding_box(b).extent(), Vec3(2, 3, 4));
  const Mesh s = test::icosphere(4, 2.0);
  EXPECT_NEAR(enclosed_volume(s), 4.0 / 3.0 * M_PI * 8.0, 0.02 * 33.5);
  const auto n = vertex_normals(s);
  for (int v = 0; v < s.num_vertices(); ++v)
    EXPECT_GT(n[static_cast<size_t>(v)].dot(s.positions[static_cast<size_t>(v)].normalized()), 0.99);
}

TEST(Mesh, ValidateRejectsOutOfRangeAndNaN) {
  Mesh m = test::box({0, 0, 0}, {1, 1, 1});
  EXPECT_NO_THROW(validate(m));
  m.faces[3][1] = 99;
  EXPECT_THROW(validate(m, "x.stl"), InvalidInput);
  m.faces[3][1] = 1;
  m.positions[2].x() = std::nan("");
  try {
    validate(m, "x.stl");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("x.stl: vertex 2"), std::string::npos);
  }
}

}  // namespace
}  // namespace orthoset
