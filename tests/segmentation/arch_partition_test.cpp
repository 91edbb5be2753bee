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

// An extraction case: the right first premolar (44) is missing and its space has closed, so every tooth
// behind it stands a premolar's width (7 mm) nearer the midline. The molars keep their numbers (46, 47
// are not renumbered 45, 46), the canine stays 43, and the one premolar left is one premolar (44 or 45:
// the two are equally wide, so which one was extracted is not decided by widths). Without closed spaces
// (the option empty) the molars shift.
TEST(ArchPartition, ClosedExtractionSpaceKeepsTheNumbersBehindIt) {
  const double w[7] = {5.4, 5.9, 6.9, 7.0, 7.1, 11.0, 10.5};
  std::vector<ArchPiece> pieces;
  std::map<int, int> piece_of;  // FDI -> piece
  for (int side : {1, -1}) {
    double s = 0;
    for (int p = 0; p < 7; ++p) {
      if (side == 1 && p == 3) continue;  // 44 extracted, space closed
      const double a = s, b = s + w[p];
      s = b;
      piece_of[(side > 0 ? 40 : 30) + p + 1] = static_cast<int>(pieces.size());
      pieces.push_back(side > 0 ? piece(a + 0.5, b - 0.5) : piece(-b + 0.5, -a - 0.5));
    }
  }
  const auto by = pieces_by_tooth(partition_arch(pieces, Jaw::kLower));
  EXPECT_EQ(by.size(), 13u);
  for (const auto& [fdi, pc] : piece_of) {
    const int f = fdi == 45 ? (by.count(44) ? 44 : 45) : fdi;
    ASSERT_TRUE(by.count(f)) << fdi;
    EXPECT_EQ(by.at(f), std::vector<int>{pc}) << fdi;
  }
  EXPECT_FALSE(by.count(44) && by.count(45));
  PartitionOptions no_closed;
  no_closed.closed_positions.clear();
  const auto shifted = pieces_by_tooth(partition_arch(pieces, Jaw::kLower, no_closed));
  EXPECT_NE(shifted.count(46) ? shifted.at(46) : std::vector<int>{}, std::vector<int>{piece_of.at(46)});
}

// The right molars 46 and 47 (21.5 mm together, the embrasure between them at several places), each
// cut by its fissures into three cusp pieces. Grooves: the pass between two cusps of one crown lies
// 0.5 mm under their tops, the one across the embrasure 3 mm. With the grooves no tooth holds pieces of
// both crowns, and each crown's pieces form one tooth, wherever the embrasure lies.
TEST(ArchPartition, GroovesKeepTheCuspsOfTwoMolarsApart) {
  for (double w46 : {9.0, 10.0, 11.0, 12.0, 13.0}) {
    auto pieces = lower_arch();
    pieces.erase(pieces.begin() + 5, pieces.begin() + 7);  // right 46, 47: replaced by cusp pieces
    const double s0 = 32.8, s1 = s0 + w46, s2 = s0 + 21.5;
    std::vector<int> crown_of(pieces.size(), 0);
    std::vector<PieceGroove> grooves;
    for (int crown : {46, 47}) {
      const double a = crown == 46 ? s0 : s1, b = crown == 46 ? s1 : s2, third = (b - a) / 3;
      for (int u = 0; u < 3; ++u) {
        const int id = static_cast<int>(pieces.size());
        pieces.push_back(piece(a + u * third + 0.25, a + (u + 1) * third - 0.25));
        crown_of.push_back(crown);
        if (u > 0 || crown == 47) grooves.push_back({id - 1, id, u > 0 ? 0.5 : 3.0});
      }
    }
    const ArchPartition r = partition_arch(pieces, Jaw::kLower, {}, grooves);
    int whole[2] = {0, 0};
    for (const auto& t : r.teeth) {
      std::map<int, int> crowns;
      for (const auto& p : t.parts)
        if (crown_of[static_cast<size_t>(p.piece)] > 0) ++crowns[crown_of[static_cast<size_t>(p.piece)]];
      EXPECT_LE(crowns.size(), 1u) << "46 width " << w46 << ": tooth " << t.fdi << " spans both molars";
      for (const auto& [crown, count] : crowns)
        if (count == 3) ++whole[crown - 46];
    }
    EXPECT_EQ(whole[0], 1) << "46 width " << w46;
    EXPECT_EQ(whole[1], 1) << "46 width " << w46;
  }
}

// Grooves order-free: the same grooves given as (b, a), or twice, give the same teeth.
TEST(ArchPartition, GroovesDoNotDependOnTheirOrder) {
  auto pieces = lower_arch();
  pieces[5] = piece(32.8, 37.5);
  pieces.push_back(piece(36.5, 40.0));
  pieces.push_back(piece(39.0, 42.8));
  const std::vector<PieceGroove> g = {{5, 14, 0.4}, {14, 15, 0.6}, {15, 6, 2.5}};
  std::vector<PieceGroove> flipped;
  for (const auto& x : g) flipped.push_back({x.b, x.a, x.depth}), flipped.push_back(x);
  EXPECT_EQ(pieces_by_tooth(partition_arch(pieces, Jaw::kLower, {}, g)),
            pieces_by_tooth(partition_arch(pieces, Jaw::kLower, {}, flipped)));
  const auto by = pieces_by_tooth(partition_arch(pieces, Jaw::kLower, {}, g));
  ASSERT_TRUE(by.count(46));
  EXPECT_EQ(by.at(46).size(), 3u);
}

}  // namespace
}  // namespace orthoset
