// Curvature on real scans: the grooves between crowns and gum (vertices on the tooth/gingiva label
// boundary of the ground truth) must come out concave, i.e. with a negative minimum curvature.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "orthoset/geometry/curvature.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/topology.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct GrooveStats {
  double groove_median = 0.0, other_median = 0.0, groove_negative_fraction = 0.0;
  size_t groove_count = 0;
};

GrooveStats groove_stats(const std::string& id, double radius) {
  const auto dir = test::scans_dir();
  const Mesh mesh = read_mesh(dir / (id + ".ply"));
  const ToothLabels labels = read_labels(dir / (id + ".json"));
  check_labels_match(labels, mesh, id + ".json", id + ".ply");
  const Curvature k = principal_curvature(mesh, {.radius = radius});
  const MeshTopology topo(mesh);
  std::vector<double> groove, other;
  int negative = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const bool tooth = labels.labels[static_cast<size_t>(v)] != 0;
    bool boundary = false;
    for (int u : topo.vertex_neighbors(v)) boundary |= (labels.labels[static_cast<size_t>(u)] != 0) != tooth;
    (boundary ? groove : other).push_back(k.k_min[static_cast<size_t>(v)]);
    negative += boundary && k.k_min[static_cast<size_t>(v)] < 0.0;
  }
  GrooveStats s;
  s.groove_median = median(groove);
  s.other_median = median(other);
  s.groove_count = groove.size();
  s.groove_negative_fraction =
      groove.empty() ? 0.0 : static_cast<double>(negative) / static_cast<double>(groove.size());
  return s;
}

TEST(CurvatureScan, GingivalGroovesAreConcave) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  std::vector<std::string> ids;
  // One scan of each source and jaw present.
  for (const char* prefix : {"t3ds-", "alsh-", "iosseg-"}) {
    for (const char* jaw : {"-upper.ply", "-lower.ply"}) {
      std::vector<std::string> found;
      for (const auto& e : std::filesystem::directory_iterator(test::scans_dir())) {
        const std::string name = e.path().filename().string();
        if (name.starts_with(prefix) && name.ends_with(jaw)) found.push_back(e.path().stem().string());
      }
      std::sort(found.begin(), found.end());
      if (!found.empty()) ids.push_back(found.front());
    }
  }
  ASSERT_GE(ids.size(), 3u);
  for (const auto& id : ids) {
    const GrooveStats s = groove_stats(id, 1.0);
    std::printf(
        "%-24s groove vertices %5zu  median k_min groove %+.3f /mm, elsewhere %+.3f /mm, %.0f%% negative\n",
        id.c_str(), s.groove_count, s.groove_median, s.other_median, 100.0 * s.groove_negative_fraction);
    EXPECT_GT(s.groove_count, 100u) << id;
    EXPECT_LT(s.groove_median, -0.3) << id;
    EXPECT_LT(s.groove_median, s.other_median - 0.3) << id;
    EXPECT_GT(s.groove_negative_fraction, 0.75) << id;
  }
}

}  // namespace
}  // namespace orthoset
