#include "orthoset/segmentation/vertex_link.hpp"

#include <gtest/gtest.h>

#include <set>

#include "test_support.hpp"

namespace orthoset {
namespace {

// The number of distinct runs among v's neighbours whose flag is `value`.
int runs_of(const MeshTopology& topo, const std::vector<char>& flags, int v,
            const std::array<int, kMaxLinkSize>& run, char value) {
  std::set<int> roots;
  const auto nbrs = topo.vertex_neighbors(v);
  for (size_t i = 0; i < nbrs.size(); ++i)
    if (flags[static_cast<size_t>(nbrs[i])] == value) roots.insert(run[i]);
  return static_cast<int>(roots.size());
}

TEST(VertexLink, RunsFollowTheFlagsAroundTheRing) {
  const Mesh m = test::icosphere(3);
  const MeshTopology topo(m);
  const int v = 0;
  const auto nbrs = topo.vertex_neighbors(v);
  const int k = static_cast<int>(nbrs.size());
  ASSERT_GE(k, 5);
  std::array<int, kMaxLinkSize> run{};
  std::vector<char> flags(m.positions.size(), 0);
  // All one flag: one run, named by a member (run[i] == i for exactly one i).
  ASSERT_EQ(vertex_link_runs(topo, flags, v, run), k);
  EXPECT_EQ(runs_of(topo, flags, v, run, 0), 1);
  int named = 0;
  for (int i = 0; i < k; ++i) named += run[static_cast<size_t>(i)] == i ? 1 : 0;
  EXPECT_EQ(named, 1);
  // Two opposite neighbours flagged (neighbours that share no edge opposite v): two flagged runs
  // and two unflagged ones between them, whatever order vertex_neighbors lists the ring in.
  const int a = nbrs[0];
  int b = -1;
  for (int w : nbrs) {
    bool adjacent = w == a;
    for (int u : topo.vertex_neighbors(a)) adjacent = adjacent || u == w;
    if (!adjacent) b = w;
  }
  ASSERT_GE(b, 0);
  flags[static_cast<size_t>(a)] = flags[static_cast<size_t>(b)] = 1;
  ASSERT_EQ(vertex_link_runs(topo, flags, v, run), k);
  EXPECT_EQ(runs_of(topo, flags, v, run, 1), 2);
  EXPECT_EQ(runs_of(topo, flags, v, run, 0), 2);
  // a's ring neighbours flagged too: they join a's run; around a closed ring flagged and unflagged runs
  // alternate, so there are as many of each.
  for (int w : nbrs) {
    bool next_to_a = false;
    for (int u : topo.vertex_neighbors(a)) next_to_a = next_to_a || u == w;
    if (next_to_a) flags[static_cast<size_t>(w)] = 1;
  }
  ASSERT_EQ(vertex_link_runs(topo, flags, v, run), k);
  const int flagged_runs = runs_of(topo, flags, v, run, 1);
  EXPECT_EQ(flagged_runs, runs_of(topo, flags, v, run, 0));
  EXPECT_GE(flagged_runs, 1);
  EXPECT_LE(flagged_runs, 2);
}

}  // namespace
}  // namespace orthoset
