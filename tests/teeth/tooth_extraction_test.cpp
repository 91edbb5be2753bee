#include "orthoset/teeth/tooth_extraction.hpp"

#include <filesystem>
#include <set>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/topology.hpp"
#include "orthoset/teeth/weld_labels.hpp"
#include "teeth/arch_fixture.hpp"

namespace orthoset {
namespace {

// The properties every cut must have: crown + gum faces = arch faces; margins shared exactly; no
// vertex on two teeth; each crown one patch with one loop; no crown on the scan border.
void expect_clean_cut(const Mesh& arch, const ArchParts& parts) {
  size_t faces = parts.gum.faces.size();
  std::vector<int> owner(arch.positions.size(), -1);
  const MeshTopology topo(arch);
  for (size_t t = 0; t < parts.teeth.size(); ++t) {
    const ToothPart& tooth = parts.teeth[t];
    faces += tooth.crown.faces.size();
    const ManifoldReport r = manifold_report(tooth.crown);
    EXPECT_EQ(r.components, 1) << "tooth " << tooth.fdi;
    EXPECT_EQ(r.boundary_loops, 1) << "tooth " << tooth.fdi;
    for (size_t v = 0; v < tooth.vertex_map.size(); ++v) {
      const int a = tooth.vertex_map[v];
      EXPECT_EQ(owner[static_cast<size_t>(a)], -1) << "vertex " << a << " is on two teeth";
      owner[static_cast<size_t>(a)] = static_cast<int>(t);
      EXPECT_EQ(tooth.crown.positions[v], arch.positions[static_cast<size_t>(a)]);
      EXPECT_FALSE(topo.is_boundary_vertex(a)) << "tooth " << tooth.fdi << " touches the scan border";
    }
    // Margin vertices are gum vertices too, and exactly the crown's border.
    std::set<int> gum_vertices(parts.gum_vertex_map.begin(), parts.gum_vertex_map.end());
    for (int v : tooth.margin) {
      EXPECT_TRUE(gum_vertices.count(v))
          << "margin vertex " << v << " of tooth " << tooth.fdi << " not in the gum";
      EXPECT_TRUE(parts.is_margin[static_cast<size_t>(v)]);
    }
  }
  EXPECT_EQ(faces, arch.faces.size());
  // Margins counted from the flags equal the loops' vertices.
  size_t margin_vertices = 0;
  for (const auto& tooth : parts.teeth) margin_vertices += tooth.margin.size();
  EXPECT_EQ(margin_vertices,
            static_cast<size_t>(std::count(parts.is_margin.begin(), parts.is_margin.end(), true)));
}

TEST(ToothExtraction, SyntheticArchCutsIntoSixCrownsAndOneGum) {
  const test::SyntheticArch a = test::synthetic_arch();
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  ASSERT_EQ(parts.teeth.size(), 6u);
  EXPECT_TRUE(parts.dropped.empty());
  EXPECT_EQ(parts.teeth.front().fdi, 11);  // ascending FDI
  expect_clean_cut(a.mesh, parts);
  EXPECT_EQ(manifold_report(parts.gum).boundary_loops, 7);  // the scan border + six margins
}

TEST(ToothExtraction, TouchingCrownsAreSeparatedByAGumPapilla) {
  test::SyntheticArch a = test::synthetic_arch();
  // Relabel: tooth 12 grows into tooth 11's gum gap until they touch.
  for (size_t v = 0; v < a.labels.size(); ++v) {
    const Vec3& p = a.mesh.positions[v];
    if (a.labels[v] == 0 && p.x() > -16 && p.x() < -4.0 && std::abs(p.y() - (-0.015 * p.x() * p.x())) < 2.0)
      a.labels[v] = 12;
  }
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  expect_clean_cut(a.mesh, parts);
}

TEST(ToothExtraction, SpecksAreDroppedAndHolesFilled) {
  test::SyntheticArch a = test::synthetic_arch();
  // A gum vertex inside crown 11 (a hole) and a lone labelled vertex in the gum (a speck).
  size_t inside = 0, speck = 0;
  for (size_t v = 0; v < a.labels.size(); ++v) {
    const Vec3& p = a.mesh.positions[v];
    if ((p - a.centres[2]).head<2>().norm() < 0.3) inside = v;
    if ((p.head<2>() - Eigen::Vector2d(0.0, 5.0)).norm() < 0.3) speck = v;
  }
  a.labels[inside] = 0;
  a.labels[speck] = 22;
  const ArchParts parts = extract_parts(a.mesh, a.labels);
  ASSERT_EQ(parts.teeth.size(), 6u);
  expect_clean_cut(a.mesh, parts);
  EXPECT_GE(parts.vertex_tooth[inside], 0);
  EXPECT_EQ(parts.vertex_tooth[speck], -1);
}

TEST(ToothExtraction, WrongLabelCountIsRejected) {
  const test::SyntheticArch a = test::synthetic_arch();
  std::vector<int> labels = a.labels;
  labels.pop_back();
  EXPECT_THROW(extract_parts(a.mesh, labels), InvalidInput);
  EXPECT_THROW(extract_parts(a.mesh, std::vector<int>(a.labels.size(), 0)), InvalidInput);
}

TEST(ToothExtraction, RealScansCutCleanly) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  for (const std::string& id : test::clean_scan_ids()) {
    SCOPED_TRACE(id);
    const test::Scan s = test::load_scan(id);
    const ArchParts parts = extract_parts(s.mesh, s.labels);
    EXPECT_GE(parts.teeth.size(), 12u);
    EXPECT_TRUE(parts.dropped.empty());
    expect_clean_cut(s.mesh, parts);
  }
}

}  // namespace
}  // namespace orthoset

namespace orthoset {
namespace {

// The `alsh` scans store their crown-gum seams as unwelded duplicate vertices (one copy labelled with
// the tooth, one gum, and between touching crowns one copy per tooth); welded first (the tooth label wins
// over gum, two teeth make gum), 10 of the 11 are cut cleanly (3 without welding). The one left,
// alsh-013C-upper, has a hole in crown 11 (two loops).
TEST(ToothExtraction, AlshScansAreAcceptedOnceWelded) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  int scans = 0, before = 0, after = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::scans_dir())) {
    const std::string id = e.path().stem().string();
    if (e.path().extension() != ".ply" || id.rfind("alsh", 0) != 0) continue;
    SCOPED_TRACE(id);
    ++scans;
    const test::Scan s = test::load_scan(id);
    try {
      extract_parts(s.mesh, s.labels);
      ++before;
    } catch (const TopologyError&) {
    }
    const WeldedArch w = weld_labelled_arch(s.mesh, s.labels);
    EXPECT_EQ(w.mesh.num_vertices() + w.merged, s.mesh.num_vertices());
    try {
      const ArchParts parts = extract_parts(w.mesh, w.labels);
      EXPECT_GE(parts.teeth.size(), 10u);
      ++after;
    } catch (const TopologyError& ex) {
      EXPECT_EQ(id, "alsh-013C-upper") << ex.what();
    }
  }
  EXPECT_EQ(scans, 11);
  EXPECT_EQ(before, 3);
  EXPECT_EQ(after, 10);
}

}  // namespace
}  // namespace orthoset
