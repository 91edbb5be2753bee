#include "orthoset/synth/implicit_mesher.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <mutex>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"

namespace orthoset {

Mesh mesh_implicit(const ScalarField& field, const ImplicitMeshOptions& o) {
  if (!(o.voxel_size > 0)) throw InvalidInput("mesh_implicit: the voxel size must be positive");
  if (o.bounds.empty()) throw InvalidInput("mesh_implicit: the sampling box is empty");
  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });

  const double v = o.voxel_size;
  const float background = static_cast<float>(o.band_voxels * v);
  constexpr int kLeaf = 8;
  auto lo = [&](double x) { return static_cast<int>(std::floor(x / v / kLeaf)) * kLeaf; };
  auto hi = [&](double x) { return static_cast<int>(std::ceil(x / v / kLeaf)) * kLeaf; };
  const openvdb::Coord cmin(lo(o.bounds.min.x()), lo(o.bounds.min.y()), lo(o.bounds.min.z()));
  const openvdb::Coord cmax(hi(o.bounds.max.x()), hi(o.bounds.max.y()), hi(o.bounds.max.z()));
  const int nx = (cmax.x() - cmin.x()) / kLeaf, ny = (cmax.y() - cmin.y()) / kLeaf,
            nz = (cmax.z() - cmin.z()) / kLeaf;
  const size_t nblocks = static_cast<size_t>(nx) * static_cast<size_t>(ny) * static_cast<size_t>(nz);
  auto block_origin = [&](size_t b) {
    const int i = static_cast<int>(b % static_cast<size_t>(nx));
    const int j = static_cast<int>((b / static_cast<size_t>(nx)) % static_cast<size_t>(ny));
    const int k = static_cast<int>(b / (static_cast<size_t>(nx) * static_cast<size_t>(ny)));
    return openvdb::Coord(cmin.x() + i * kLeaf, cmin.y() + j * kLeaf, cmin.z() + k * kLeaf);
  };

  // 1. Which blocks can hold the surface (the centre value bounds the values in the block).
  report(o.progress, 0.0, "sampling");
  const double reach = o.lipschitz * (0.5 * std::sqrt(3.0) * (kLeaf - 1) + o.band_voxels) * v;
  std::vector<unsigned char> near(nblocks, 0);
  tbb::parallel_for(size_t{0}, nblocks, [&](size_t b) {
    const openvdb::Coord c = block_origin(b);
    const Vec3 centre((c.x() + 0.5 * (kLeaf - 1)) * v, (c.y() + 0.5 * (kLeaf - 1)) * v,
                      (c.z() + 0.5 * (kLeaf - 1)) * v);
    near[b] = std::abs(field(centre)) <= reach ? 1 : 0;
  });
  std::vector<size_t> blocks;
  for (size_t b = 0; b < nblocks; ++b) {
    if (near[b]) blocks.push_back(b);
  }

  // 2. Fill those blocks in parallel.
  constexpr size_t kVoxels = kLeaf * kLeaf * kLeaf;
  std::vector<float> values(blocks.size() * kVoxels);
  tbb::parallel_for(size_t{0}, blocks.size(), [&](size_t n) {
    const openvdb::Coord c = block_origin(blocks[n]);
    float* out = values.data() + n * kVoxels;
    // OpenVDB leaf offset order: x major, then y, then z.
    for (int i = 0; i < kLeaf; ++i) {
      for (int j = 0; j < kLeaf; ++j) {
        for (int k = 0; k < kLeaf; ++k) {
          const Vec3 p((c.x() + i) * v, (c.y() + j) * v, (c.z() + k) * v);
          *out++ = static_cast<float>(field(p));
        }
      }
    }
  });
  report(o.progress, 0.6, "sampling");

  // 3. Build the sparse level set (serial insertion, deterministic order), flood the sign inwards.
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(background);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(v));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  openvdb::FloatTree& tree = grid->tree();
  for (size_t n = 0; n < blocks.size(); ++n) {
    const float* val = values.data() + n * kVoxels;
    bool any = false;
    for (size_t q = 0; q < kVoxels && !any; ++q) any = std::abs(val[q]) < background;
    if (!any) continue;
    auto* leaf = tree.touchLeaf(block_origin(blocks[n]));
    for (openvdb::Index q = 0; q < kVoxels; ++q) {
      const float f = val[q];
      if (std::abs(f) < background) {
        leaf->setValueOn(q, f);
      } else {
        leaf->setValueOff(q, f > 0 ? background : -background);
      }
    }
  }
  openvdb::tools::signedFloodFill(tree);
  report(o.progress, 0.7, "meshing");

  // 4. Extract the surface.
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, 0.0);
  Mesh mesh;
  mesh.positions.reserve(points.size());
  for (const auto& p : points) mesh.positions.emplace_back(p.x(), p.y(), p.z());
  mesh.faces.reserve(triangles.size() + 2 * quads.size());
  for (const auto& t : triangles) {
    mesh.faces.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
  }
  for (const auto& q : quads) {
    const int a = static_cast<int>(q[0]), b = static_cast<int>(q[1]), c = static_cast<int>(q[2]),
              d = static_cast<int>(q[3]);
    const auto& P = mesh.positions;
    if ((P[static_cast<size_t>(a)] - P[static_cast<size_t>(c)]).squaredNorm() <=
        (P[static_cast<size_t>(b)] - P[static_cast<size_t>(d)]).squaredNorm()) {
      mesh.faces.push_back({a, b, c});
      mesh.faces.push_back({a, c, d});
    } else {
      mesh.faces.push_back({a, b, d});
      mesh.faces.push_back({b, c, d});
    }
  }
  if (enclosed_volume(mesh) < 0) {
    for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  }
  report(o.progress, 1.0, "meshing");
  return mesh;
}

}  // namespace orthoset
