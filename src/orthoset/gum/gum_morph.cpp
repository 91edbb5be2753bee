#include "orthoset/gum/gum_morph.hpp"

#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>

#include "orthoset/gum/point_grid.hpp"
#include "orthoset/mesh/error.hpp"

namespace orthoset {

std::vector<char> scan_border_flags(const Mesh& arch) {
  return detail::border_flags(arch);
}

GumWeights gather_weights(const Vec3& origin, std::vector<int> free_vertices, int num_teeth, double tolerance,
                          const ResponseFn& response) {
  constexpr double kRot = 0.35;   // |R - I| for 20 degrees
  constexpr double kShift = 3.0;  // mm
  constexpr size_t kChunk = 2048;
  const size_t n = free_vertices.size();
  const size_t chunks = (n + kChunk - 1) / kChunk;
  struct Piece {
    std::vector<int> count, tooth;
    std::vector<std::array<float, 4>> g;
  };
  std::vector<Piece> pieces(chunks);
  const auto nt = static_cast<size_t>(num_teeth);
  tbb::parallel_for(size_t{0}, chunks, [&](size_t c) {
    Piece& piece = pieces[c];
    std::vector<double> buf(4 * nt);
    for (size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
      std::fill(buf.begin(), buf.end(), 0.0);
      response(i, buf.data());
      int count = 0;
      for (size_t t = 0; t < nt; ++t) {
        const double* g = buf.data() + 4 * t;
        const double effect =
            kRot * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) + kShift * std::abs(g[3]);
        if (!(effect >= tolerance)) continue;
        piece.tooth.push_back(static_cast<int>(t));
        piece.g.push_back({static_cast<float>(g[0]), static_cast<float>(g[1]), static_cast<float>(g[2]),
                           static_cast<float>(g[3])});
        ++count;
      }
      piece.count.push_back(count);
    }
  });
  GumWeights w;
  w.origin = origin;
  w.vertex = std::move(free_vertices);
  w.offsets.reserve(n + 1);
  w.offsets.push_back(0);
  for (const Piece& piece : pieces) {
    for (int c : piece.count) w.offsets.push_back(w.offsets.back() + c);
    w.tooth.insert(w.tooth.end(), piece.tooth.begin(), piece.tooth.end());
    w.g.insert(w.g.end(), piece.g.begin(), piece.g.end());
  }
  return w;
}

GumMorph::GumMorph(const Mesh& arch, const ArchParts& parts, GumWeights weights)
    : num_teeth_(static_cast<int>(parts.teeth.size())),
      origin_(weights.origin),
      weights_(std::move(weights)) {
  if (parts.vertex_tooth.size() != arch.positions.size()) {
    throw InvalidInput(fmt::format("gum morph: the segmentation has {} vertices, the arch {}",
                                   parts.vertex_tooth.size(), arch.positions.size()));
  }
  if (num_teeth_ > kMaxTeeth) {
    throw InvalidInput(fmt::format("gum morph: {} teeth, at most {} supported", num_teeth_, kMaxTeeth));
  }
  if (weights_.offsets.size() != weights_.vertex.size() + 1) {
    throw InvalidInput("gum morph: blend weights are inconsistent (offsets do not match vertices)");
  }
  rest_.resize(arch.positions.size());
  for (size_t v = 0; v < rest_.size(); ++v) rest_[v] = arch.positions[v];
  vertex_tooth_ = parts.vertex_tooth;
  free_row_.assign(rest_.size(), -1);
  for (size_t i = 0; i < weights_.vertex.size(); ++i) {
    const int v = weights_.vertex[i];
    if (v < 0 || static_cast<size_t>(v) >= rest_.size() || vertex_tooth_[static_cast<size_t>(v)] >= 0) {
      throw InvalidInput(
          fmt::format("gum morph: blend weights name vertex {}, which is not a gum vertex", v));
    }
    free_row_[static_cast<size_t>(v)] = static_cast<int>(i);
  }
  for (int t : weights_.tooth) {
    if (t < 0 || t >= num_teeth_)
      throw InvalidInput("gum morph: blend weights name a tooth that does not exist");
  }
  if (weights_.has_release()) {
    const auto& o = weights_.release_offsets;
    bool ok = o.size() == static_cast<size_t>(num_teeth_) + 1 && o.front() == 0 &&
              static_cast<size_t>(o.back()) == weights_.release_vertex.size() &&
              weights_.release_g.size() == weights_.release_vertex.size() &&
              weights_.release_border_count.size() == static_cast<size_t>(num_teeth_);
    for (size_t t = 0; ok && t < static_cast<size_t>(num_teeth_); ++t)
      ok = o[t] <= o[t + 1] && weights_.release_border_count[t] >= 0 &&
           weights_.release_border_count[t] <= o[t + 1] - o[t];
    for (int v : weights_.release_vertex)
      ok = ok && v >= 0 && static_cast<size_t>(v) < rest_.size() && vertex_tooth_[static_cast<size_t>(v)] < 0;
    if (!ok) throw InvalidInput("gum morph: the border release weights are inconsistent");
  }
}

void GumMorph::add_border_release(int t, const Eigen::Isometry3d& m, double share,
                                  std::span<Vec3> positions) const noexcept {
  if (!weights_.has_release() || t < 0 || t >= num_teeth_ || positions.size() != rest_.size() ||
      !(share > 0.0))
    return;
  Eigen::Matrix<double, 3, 4> d;
  d.leftCols<3>() = m.linear() - Eigen::Matrix3d::Identity();
  d.col(3) = m.linear() * origin_ + m.translation() - origin_;
  d *= std::min(share, 1.0);
  const auto ti = static_cast<size_t>(t);
  for (auto k = static_cast<size_t>(weights_.release_offsets[ti]);
       k < static_cast<size_t>(weights_.release_offsets[ti + 1]); ++k) {
    const auto& g = weights_.release_g[k];
    positions[static_cast<size_t>(weights_.release_vertex[k])] +=
        d.col(0) * double{g[0]} + d.col(1) * double{g[1]} + d.col(2) * double{g[2]} + d.col(3) * double{g[3]};
  }
}

std::span<const int> GumMorph::release_border(int t) const noexcept {
  if (!weights_.has_release() || t < 0 || t >= num_teeth_) return {};
  const auto ti = static_cast<size_t>(t);
  return std::span<const int>(weights_.release_vertex)
      .subspan(static_cast<size_t>(weights_.release_offsets[ti]),
               static_cast<size_t>(weights_.release_border_count[ti]));
}

std::span<const int> GumMorph::release_vertices(int t) const noexcept {
  if (!weights_.has_release() || t < 0 || t >= num_teeth_) return {};
  const auto ti = static_cast<size_t>(t);
  return std::span<const int>(weights_.release_vertex)
      .subspan(static_cast<size_t>(weights_.release_offsets[ti]),
               static_cast<size_t>(weights_.release_offsets[ti + 1] - weights_.release_offsets[ti]));
}

bool GumMorph::apply(std::span<const Eigen::Isometry3d> motions, std::span<Vec3> positions) const noexcept {
  if (motions.size() != static_cast<size_t>(num_teeth_) || positions.size() != rest_.size()) return false;
  // Tooth vertices: the motion itself (so a margin lands exactly where its crown's motion puts it).
  // Gum displacements: D = M' - [I|0] with M' the motion relative to origin_ (the frame of the g).
  std::array<Eigen::Matrix<double, 3, 4>, kMaxTeeth> d;
  std::array<Eigen::Matrix<double, 3, 4>, kMaxTeeth> m;
  for (int t = 0; t < num_teeth_; ++t) {
    const auto& mt = motions[static_cast<size_t>(t)];
    const auto ti = static_cast<size_t>(t);
    m[ti] = mt.matrix().topRows<3>();
    d[ti].leftCols<3>() = mt.linear() - Eigen::Matrix3d::Identity();
    d[ti].col(3) = mt.linear() * origin_ + mt.translation() - origin_;
  }
  const int n = static_cast<int>(rest_.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 8192), [&](const tbb::blocked_range<int>& range) {
    for (int v = range.begin(); v != range.end(); ++v) {
      const auto vi = static_cast<size_t>(v);
      const Vec3& p = rest_[vi];
      const int t = vertex_tooth_[vi];
      if (t >= 0) {
        const auto& mt = m[static_cast<size_t>(t)];
        positions[vi] = mt.leftCols<3>() * p + mt.col(3);
      } else if (const int row = free_row_[vi]; row >= 0) {
        Vec3 u = Vec3::Zero();
        const auto b = static_cast<size_t>(weights_.offsets[static_cast<size_t>(row)]);
        const auto e = static_cast<size_t>(weights_.offsets[static_cast<size_t>(row) + 1]);
        for (size_t k = b; k < e; ++k) {
          const auto& g = weights_.g[k];
          const auto& dt = d[static_cast<size_t>(weights_.tooth[k])];
          u += dt.col(0) * double{g[0]} + dt.col(1) * double{g[1]} + dt.col(2) * double{g[2]} +
               dt.col(3) * double{g[3]};
        }
        positions[vi] = p + u;
      } else {
        positions[vi] = p;
      }
    }
  });
  return true;
}

}  // namespace orthoset
