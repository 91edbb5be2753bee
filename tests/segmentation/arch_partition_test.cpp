#include "orthoset/segmentation/arch_partition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace orthoset {
namespace {

// A piece covering arch positions [lo, hi] (mm) with 0.25 mm² of surface per 0.1 mm.
ArchPiece piece(double lo, double hi, double discard = 10) {
  ArchPiece p;
  for (double s = lo; s <= hi; s += 0.1) p.s.push_back(s), p.area.push_back(0.25);
  p.discard_cost = discard;
  return p;
}

// Crown pieces of a lower arch with the typical widths, eroded by 0.5 mm at each side; position 1..7 per
// side.
std::vector<ArchPiece> lower_arch(const std::vector<int>& skip = {}) {
  const double w[7] = {5.4, 5.9, 6.9, 7.0, 7.1, 11.0, 10.5};
  std::vector<ArchPiece> out;
  for (int side : {1, -1}) {
    double s = 0;
    for (int p = 0; p < 7; ++p) {
      const double a = s, b = s + w[p];
      s = b;
      if (side == 1 && std::find(skip.begin(), skip.end(), p + 1) != skip.end()) continue;
      out.push_back(side > 0 ? piece(a + 0.5, b - 0.5) : piece(-b + 0.5, -a - 0.5));
    }
  }
  return out;
}

std::map<int, std::vector<int>> pieces_by_tooth(const ArchPartition& r) {
  std::map<int, std::vector<int>> out;
  for (const auto& t : r.teeth)
    for (const auto& p : t.parts) out[t.fdi].push_back(p.piece);
  return out;
}

TEST(ArchPartition, NumbersOnePiecePerTooth) {
  const ArchPartition r = partition_arch(lower_arch(), Jaw::kLower);
  ASSERT_EQ(r.teeth.size(), 14u);
  const auto by = pieces_by_tooth(r);
  for (int p = 1; p <= 7; ++p) {
    EXPECT_EQ(by.at(40 + p), std::vector<int>{p - 1});  // +arch side = patient's right in a lower jaw
    EXPECT_EQ(by.at(30 + p), std::vector<int>{p + 6});
  }
}

TEST(ArchPartition, GroupsTheCuspsOfAMolarIntoOneTooth) {
  auto pieces = lower_arch();
  // The right first molar (piece 5, [32.8, 42.8]) cut by its fissures into three cusp pieces.
  pieces[5] = piece(32.8, 37.5);
  pieces.push_back(piece(36.5, 40.0));
  pieces.push_back(piece(39.0, 42.8));
  const auto by = pieces_by_tooth(partition_arch(pieces, Jaw::kLower));
  ASSERT_TRUE(by.count(46));
  EXPECT_EQ(by.at(46).size(), 3u);
  EXPECT_TRUE(by.count(47));
  EXPECT_FALSE(by.count(48));
}

TEST(ArchPartition, CutsJoinedIncisorsApart) {
  auto pieces = lower_arch();
  // Right central and lateral incisors joined by a weak groove: one piece [0.5, 10.8].
  pieces[0] = piece(0.5, 10.8);
  pieces.erase(pieces.begin() + 1);
  const ArchPartition r = partition_arch(pieces, Jaw::kLower);
  const auto by = pieces_by_tooth(r);
  ASSERT_TRUE(by.count(41) && by.count(42));
  EXPECT_EQ(by.at(41), std::vector<int>{0});
  EXPECT_EQ(by.at(42), std::vector<int>{0});
  EXPECT_TRUE(by.count(47));
}

TEST(ArchPartition, MissingPremolarLeavesItsNumberFree) {
  const auto by = pieces_by_tooth(partition_arch(lower_arch({4}), Jaw::kLower));
  EXPECT_FALSE(by.count(44));
  for (int f : {41, 42, 43, 45, 46, 47}) EXPECT_TRUE(by.count(f)) << f;
}

TEST(ArchPartition, LeavesOutACheapGingivalFold) {
  auto pieces = lower_arch();
  pieces.push_back(piece(18.0, 20.0, 0.1));  // small, low piece between the canine and the premolar
  const auto by = pieces_by_tooth(partition_arch(pieces, Jaw::kLower));
  for (const auto& [fdi, ps] : by)
    EXPECT_EQ(std::count(ps.begin(), ps.end(), static_cast<int>(pieces.size()) - 1), 0) << fdi;
  EXPECT_EQ(by.size(), 14u);
}

TEST(ArchPartition, UpperJawMirrorsTheQuadrantsAndEmptyInputGivesNoTeeth) {
  const ArchPartition r = partition_arch(lower_arch(), Jaw::kUpper);
  for (const auto& t : r.teeth) EXPECT_EQ(t.fdi / 10, t.centre > 0 ? 2 : 1);
  EXPECT_TRUE(partition_arch({}, Jaw::kLower).teeth.empty());
}

// An asymmetric arch whose true midline lies a whole lower incisor (5.4 mm) from the curve's apex, beyond
// midline_range: searched only near the apex, every number shifts by one; a midline prior there (the
// arch's mirror axis, arch_frame.hpp) puts it right.
TEST(ArchPartition, MidlinePriorFarFromTheApexGivesTheRightNumbers) {
  auto pieces = lower_arch();
  for (auto& p : pieces)
    for (double& s : p.s) s += 5.4;
  const auto shifted = pieces_by_tooth(partition_arch(pieces, Jaw::kLower));
  EXPECT_NE(shifted.count(41) ? shifted.at(41) : std::vector<int>{}, std::vector<int>{0});
  PartitionOptions o;
  o.midline_priors = {5.4};
  const ArchPartition r = partition_arch(pieces, Jaw::kLower, o);
  EXPECT_NEAR(r.midline, 5.4, 0.51);
  const auto by = pieces_by_tooth(r);
  for (int p = 1; p <= 7; ++p) {
    ASSERT_TRUE(by.count(40 + p) && by.count(30 + p)) << p;
    EXPECT_EQ(by.at(40 + p), std::vector<int>{p - 1});
    EXPECT_EQ(by.at(30 + p), std::vector<int>{p + 6});
  }
  // A prior at the apex itself changes nothing.
  o.midline_priors = {0.0};
  EXPECT_EQ(pieces_by_tooth(partition_arch(lower_arch(), Jaw::kLower, o)),
            pieces_by_tooth(partition_arch(lower_arch(), Jaw::kLower)));
}

}  // namespace
}  // namespace orthoset
