#include "orthoset/segmentation/crown_shape.hpp"

#include "orthoset/segmentation/crown_widths.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <queue>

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

double crown_free_radius(int fdi, double free_radius, double margin) {
  const double half = 0.5 * typical_crown_width(fdi);
  if (margin < 0 || half <= 0) return -1;
  return std::min(free_radius, half + margin);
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

bool centres_crown(int fdi) {
  const auto [quadrant, position] = quadrant_position(fdi);
  if (quadrant == 1 || quadrant == 2) return position >= 4;
  return (quadrant == 3 || quadrant == 4) && (position == 4 || position == 5);
}

std::vector<int> crown_centres(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                               std::span<const Seed> seeds, std::span<const PlacedSeed> placed,
                               const Vec3& occlusal, const GrowingOptions& growing,
                               const CrownCentreOptions& options) {
  CrownCentreState state;
  return crown_centres(mesh, topo, barrier, seeds, placed, occlusal, growing, options, state);
}

std::vector<int> crown_centres(const Mesh& mesh, const MeshTopology& topo, std::span<const double> barrier,
                               std::span<const Seed> seeds, std::span<const PlacedSeed> placed,
                               const Vec3& occlusal, const GrowingOptions& growing,
                               const CrownCentreOptions& options, CrownCentreState& state) {
  std::vector<int> out(seeds.size(), -1);
  const auto n = static_cast<size_t>(topo.num_vertices());
  std::map<int, Vec3> by_place;  // arch place -> the position of that tooth's first seed
  for (const PlacedSeed& q : placed)
    if (arch_place(q.fdi) >= 0) by_place.try_emplace(arch_place(q.fdi), q.position);
  std::vector<double> dist;  // path length from the seed (in its metric); +inf = not reached
  std::vector<int> core;
  using Entry = std::pair<double, int>;
  const bool all = state.all_changed || state.options.barrier != options.barrier ||
                   state.options.min_shift != options.min_shift ||
                   state.painted_wall != growing.painted_wall || state.occlusal != occlusal;
  std::vector<CrownCentreState::Entry> entries;
  for (size_t i = 0; i < seeds.size() && i < placed.size(); ++i) {
    const Seed& s = seeds[i];
    if (s.label <= 0 || !centres_crown(placed[i].fdi) || s.vertex < 0 || static_cast<size_t>(s.vertex) >= n)
      continue;
    // The direction across the arch (in the occlusal plane): normal to the line through the previous and
    // the next tooth of the arch that has a seed, or to the line to the one it has.
    const int place = arch_place(placed[i].fdi);
    const auto at = by_place.find(place);
    const auto next = std::next(at);
    const bool has_next = next != by_place.end() && next->first / 16 == place / 16;
    const bool has_prev = at != by_place.begin() && std::prev(at)->first / 16 == place / 16;
    Vec3 along = (has_next ? next->second : at->second) - (has_prev ? std::prev(at)->second : at->second);
    along -= along.dot(occlusal) * occlusal;
    if (along.norm() < 1e-9) continue;
    const Vec3 across = occlusal.cross(along.normalized());
    const bool plain = s.metric.isZero(0);
    auto length = [&](const Vec3& e) {
      return plain ? e.norm() : std::sqrt(std::max(0.0, e.dot(s.metric * e)));
    };
    const double radius = s.radius > 0 ? s.radius : growing.tooth_radius;
    const double free_radius = s.free_radius >= 0 ? s.free_radius : growing.tooth_free_radius;
    const Vec3& p = mesh.positions[static_cast<size_t>(s.vertex)];
    const CrownCentreState::Entry input{s.vertex, across, s.metric, radius, free_radius, -1};
    // The last call's centre from the same inputs, unless the barrier changed within the size limit.
    const auto same = [&](const CrownCentreState::Entry& e) {
      return e.vertex == input.vertex && e.across == input.across && e.metric == input.metric &&
             e.radius == input.radius && e.free_radius == input.free_radius;
    };
    const auto it =
        all ? state.entries.end() : std::find_if(state.entries.begin(), state.entries.end(), same);
    if (it != state.entries.end() &&
        std::none_of(state.barrier_changed.begin(), state.barrier_changed.end(), [&](int v) {
          return v >= 0 && static_cast<size_t>(v) < n &&
                 length(mesh.positions[static_cast<size_t>(v)] - p) <= radius;
        })) {
      out[i] = it->centre;
      entries.push_back(*it);
      continue;
    }
    if (dist.empty()) dist.assign(n, std::numeric_limits<double>::infinity());
    core.clear();
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
    dist[static_cast<size_t>(s.vertex)] = 0;
    heap.push({0.0, s.vertex});
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      const auto vi = static_cast<size_t>(v);
      if (d > dist[vi]) continue;
      core.push_back(v);
      for (int w : topo.vertex_neighbors(v)) {
        const auto wi = static_cast<size_t>(w);
        const double dw = d + length(mesh.positions[wi] - mesh.positions[vi]);
        if (dw >= dist[wi] || barrier[wi] == growing.painted_wall ||
            length(mesh.positions[wi] - p) > radius || (dw > free_radius && barrier[wi] >= options.barrier))
          continue;
        if (std::isinf(dist[wi])) core.push_back(-1 - w);  // listed for the reset (negative: not yet popped)
        dist[wi] = dw;
        heap.push({dw, w});
      }
    }
    Vec3 centroid = Vec3::Zero();
    int count = 0;
    for (int v : core)
      if (v >= 0) centroid += mesh.positions[static_cast<size_t>(v)], ++count;
    centroid /= static_cast<double>(std::max(1, count));
    centroid = p + (centroid - p).dot(across) * across;  // moved across the arch only
    auto across2 = [&](const Vec3& e) { return e.squaredNorm() - e.dot(occlusal) * e.dot(occlusal); };
    int best = s.vertex;
    double best_d2 = across2(p - centroid);
    for (int v : core)
      if (v >= 0) {
        const double d2 = across2(mesh.positions[static_cast<size_t>(v)] - centroid);
        if (d2 < best_d2) best_d2 = d2, best = v;
      }
    if (best != s.vertex && (mesh.positions[static_cast<size_t>(best)] - p).norm() >= options.min_shift)
      out[i] = best;
    for (int v : core)
      dist[static_cast<size_t>(v >= 0 ? v : -1 - v)] = std::numeric_limits<double>::infinity();
    entries.push_back(input);
    entries.back().centre = out[i];
  }
  state.entries = std::move(entries);
  state.barrier_changed.clear();
  state.all_changed = false;
  state.options = options;
  state.painted_wall = growing.painted_wall;
  state.occlusal = occlusal;
  return out;
}

}  // namespace orthoset
