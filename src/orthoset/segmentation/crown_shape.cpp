#include "orthoset/segmentation/crown_shape.hpp"

#include "orthoset/segmentation/crown_widths.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <iterator>
#include <map>

namespace orthoset {
namespace {

// Quadrant 1..4 and position 1..8 of a permanent tooth, or {0, 0}.
std::pair<int, int> quadrant_position(int fdi) {
  const int quadrant = fdi / 10, position = fdi % 10;
  if (position < 1 || position > 8 || quadrant < 1 || quadrant > 4) return {0, 0};
  return {quadrant, position};
}

// The place of a tooth in its arch from the patient's right to left (upper 18..11 21..28 -> 0..15,
// lower 48..41 31..38 -> 16..31); -1 for a number that is not a permanent tooth.
int arch_place(int fdi) {
  const auto [quadrant, position] = quadrant_position(fdi);
  if (quadrant == 0) return -1;
  return (quadrant <= 2 ? 0 : 16) + (quadrant == 1 || quadrant == 4 ? 8 - position : 7 + position);
}

// A per-type table's value for a permanent tooth (index: position 1..8, per jaw), 0 for any other number.
double type_value(int fdi, const std::array<double, 9>& upper, const std::array<double, 9>& lower) {
  const auto [quadrant, position] = quadrant_position(fdi);
  if (quadrant == 0) return 0.0;
  return (quadrant <= 2 ? upper : lower)[static_cast<size_t>(position)];
}

}  // namespace

double typical_crown_width(int fdi) {
  return textbook_crown_width(fdi);
}

double typical_crown_depth(int fdi) {
  static constexpr std::array<double, 9> kUpper{0, 7.0, 6.0, 8.0, 9.0, 9.0, 11.0, 11.0, 10.0};
  static constexpr std::array<double, 9> kLower{0, 6.0, 6.5, 7.5, 7.5, 8.0, 10.5, 10.0, 9.5};
  return type_value(fdi, kUpper, kLower);
}

Vec3 least_spread_axis(const Mesh& mesh) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : mesh.positions) c += p;
  c /= static_cast<double>(std::max<size_t>(1, mesh.positions.size()));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : mesh.positions) cov += (p - c) * (p - c).transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
}

std::vector<Eigen::Matrix3d> crown_metrics(std::span<const PlacedSeed> seeds, const Vec3& occlusal) {
  std::vector<Eigen::Matrix3d> out(seeds.size(), Eigen::Matrix3d::Zero());
  std::map<int, Vec3> placed;  // arch place -> the position of that tooth's first seed
  for (const PlacedSeed& s : seeds)
    if (arch_place(s.fdi) >= 0) placed.try_emplace(arch_place(s.fdi), s.position);
  const Vec3& n = occlusal;
  for (size_t i = 0; i < seeds.size(); ++i) {
    const int place = arch_place(seeds[i].fdi);
    if (place < 0) continue;
    const double across =
        std::min(1.0, typical_crown_width(seeds[i].fdi) / typical_crown_depth(seeds[i].fdi));
    if (across >= 1) continue;
    const auto at = placed.find(place);
    const auto next = std::next(at);
    const bool has_next = next != placed.end() && next->first / 16 == place / 16;
    const bool has_prev = at != placed.begin() && std::prev(at)->first / 16 == place / 16;
    // The last tooth of an arch (or of a row of seeds) keeps round limits: beyond it the gum lies along
    // the arch and across it alike (a synthetic arch's second molar took the retromolar gum).
    if (!has_next || !has_prev) continue;
    Vec3 a = next->second - std::prev(at)->second;
    a -= a.dot(n) * n;
    if (a.norm() < 1e-9) continue;
    a.normalize();
    const Vec3 b = n.cross(a);
    out[i] = a * a.transpose() + across * across * b * b.transpose() + n * n.transpose();
  }
  return out;
}

std::vector<CrownCell> crown_cells(std::span<const PlacedSeed> seeds) {
  std::vector<CrownCell> out(seeds.size());
  std::map<int, const PlacedSeed*> placed;  // arch place -> that tooth's first seed
  for (const PlacedSeed& s : seeds)
    if (arch_place(s.fdi) >= 0) placed.try_emplace(arch_place(s.fdi), &s);
  auto rival = [](const PlacedSeed* s) { return CellRival{s->position, 0.5 * typical_crown_width(s->fdi)}; };
  for (size_t i = 0; i < seeds.size(); ++i) {
    const int place = arch_place(seeds[i].fdi);
    if (place < 0) continue;
    out[i].scale = 0.5 * typical_crown_width(seeds[i].fdi);
    const auto at = placed.find(place);
    if (at != placed.begin() && std::prev(at)->first / 16 == place / 16)
      out[i].rivals[0] = rival(std::prev(at)->second);
    const auto next = std::next(at);
    if (next != placed.end() && next->first / 16 == place / 16) out[i].rivals[1] = rival(next->second);
  }
  return out;
}

}  // namespace orthoset
