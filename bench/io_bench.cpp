// I/O benchmarks: read + weld a 300k-triangle binary STL and read a binary PLY of the same mesh, with
// Orthoset and, in the same run, with the peers Assimp (aiProcess_JoinIdenticalVertices welds the STL)
// and Open3D (ReadTriangleMesh, then RemoveDuplicatedVertices for the STL) when the `bench` preset
// links them. The files are generated deterministically into a temporary folder: a 500 x 300 quad
// tessellation (300,000 triangles, 150,801 vertices) of a wavy, noisy 50 x 30 mm surface.
// Naming: BM_<Library>_<Task>; scripts/run-benchmarks.sh prints peer/Orthoset ratios per task.
// CPU time is the process's (all threads), so a peer's worker threads count; the counters give the
// vertex count each library ends with (150,801 when the STL is fully welded).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include "orthoset/io/mesh_io.hpp"

#ifdef ORTHOSET_BENCH_ASSIMP
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#endif
#ifdef ORTHOSET_BENCH_OPEN3D
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/io/TriangleMeshIO.h>
#endif

namespace {

namespace fs = std::filesystem;

constexpr int kNx = 500, kNy = 300;  // quads: 2 * 500 * 300 = 300,000 triangles

double noise(std::uint64_t i) {
  // Deterministic hash noise in [-0.5, 0.5).
  i = (i ^ (i >> 30)) * 0xbf58476d1ce4e5b9ULL;
  i = (i ^ (i >> 27)) * 0x94d049bb133111ebULL;
  i ^= i >> 31;
  return static_cast<double>(i >> 11) / 9007199254740992.0 - 0.5;
}

orthoset::Mesh surface() {
  orthoset::Mesh m;
  for (int j = 0; j <= kNy; ++j) {
    for (int i = 0; i <= kNx; ++i) {
      const double x = 0.1 * i, y = 0.1 * j;
      const double z = 2.0 * std::sin(0.3 * x) * std::cos(0.2 * y) +
                       0.01 * noise(static_cast<std::uint64_t>(j * 1000 + i));
      // Float-exact positions, as scanners write them: the PLY then stores floats like a scan.
      m.positions.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
  }
  for (int j = 0; j < kNy; ++j) {
    for (int i = 0; i < kNx; ++i) {
      const int a = j * (kNx + 1) + i;
      m.faces.push_back({a, a + 1, a + kNx + 2});
      m.faces.push_back({a, a + kNx + 2, a + kNx + 1});
    }
  }
  return m;
}

struct Files {
  fs::path dir, stl, ply;
  int vertices = 0;
  Files() {
    dir = fs::temp_directory_path() / ("orthoset-io-bench-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    stl = dir / "surface.stl";
    ply = dir / "surface.ply";
    const orthoset::Mesh m = surface();
    vertices = m.num_vertices();
    orthoset::write_mesh(m, stl);
    orthoset::write_mesh(m, ply);
  }
  ~Files() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const Files& files() {
  static const Files f;
  return f;
}

void counters(benchmark::State& state, double vertices, double faces) {
  state.counters["vertices"] = vertices;
  state.counters["faces"] = faces;
  state.counters["expected_vertices"] = files().vertices;
}

void BM_Orthoset_StlReadWeld(benchmark::State& state) {
  const auto& f = files();
  orthoset::Mesh m;
  for (auto _ : state) {
    m = orthoset::read_mesh(f.stl);  // exact welding (ReadOptions default)
    benchmark::DoNotOptimize(m.positions.data());
  }
  counters(state, m.num_vertices(), m.num_faces());
}
BENCHMARK(BM_Orthoset_StlReadWeld)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_Orthoset_StlReadWeldTolerance(benchmark::State& state) {
  const auto& f = files();
  orthoset::Mesh m;
  for (auto _ : state) {
    m = orthoset::read_mesh(f.stl, {.weld_tolerance = 1e-4});  // mm
    benchmark::DoNotOptimize(m.positions.data());
  }
  counters(state, m.num_vertices(), m.num_faces());
}
BENCHMARK(BM_Orthoset_StlReadWeldTolerance)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_Orthoset_PlyRead(benchmark::State& state) {
  const auto& f = files();
  orthoset::Mesh m;
  for (auto _ : state) {
    m = orthoset::read_mesh(f.ply);
    benchmark::DoNotOptimize(m.positions.data());
  }
  counters(state, m.num_vertices(), m.num_faces());
}
BENCHMARK(BM_Orthoset_PlyRead)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

#ifdef ORTHOSET_BENCH_ASSIMP
void assimp_read(benchmark::State& state, const fs::path& path, unsigned flags) {
  double vertices = 0, faces = 0;
  for (auto _ : state) {
    Assimp::Importer importer;
    importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS);
    const aiScene* scene = importer.ReadFile(path.string(), flags);
    if (!scene || scene->mNumMeshes == 0) {
      state.SkipWithError(importer.GetErrorString());
      return;
    }
    vertices = scene->mMeshes[0]->mNumVertices;
    faces = scene->mMeshes[0]->mNumFaces;
    benchmark::DoNotOptimize(scene);
  }
  counters(state, vertices, faces);
}
// JoinIdenticalVertices compares normals too, and STL gives each corner its facet's normal, so on its
// own it welds nothing; dropping the normals first (RemoveComponent) makes it weld positions.
void BM_Assimp_StlReadWeld(benchmark::State& state) {
  assimp_read(state, files().stl, aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices);
}
BENCHMARK(BM_Assimp_StlReadWeld)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
void BM_Assimp_StlReadJoinKeepingNormals(benchmark::State& state) {
  assimp_read(state, files().stl, aiProcess_JoinIdenticalVertices);
}
BENCHMARK(BM_Assimp_StlReadJoinKeepingNormals)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
void BM_Assimp_PlyRead(benchmark::State& state) {
  assimp_read(state, files().ply, 0);
}
BENCHMARK(BM_Assimp_PlyRead)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
#endif

#ifdef ORTHOSET_BENCH_OPEN3D
void open3d_read(benchmark::State& state, const fs::path& path, bool weld) {
  double vertices = 0, faces = 0;
  for (auto _ : state) {
    open3d::geometry::TriangleMesh mesh;
    if (!open3d::io::ReadTriangleMesh(path.string(), mesh)) {
      state.SkipWithError("Open3D could not read the file");
      return;
    }
    if (weld) mesh.RemoveDuplicatedVertices();
    vertices = static_cast<double>(mesh.vertices_.size());
    faces = static_cast<double>(mesh.triangles_.size());
    benchmark::DoNotOptimize(mesh.vertices_.data());
  }
  counters(state, vertices, faces);
}
void BM_Open3D_StlReadWeld(benchmark::State& state) {
  open3d_read(state, files().stl, true);
}
BENCHMARK(BM_Open3D_StlReadWeld)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
void BM_Open3D_PlyRead(benchmark::State& state) {
  open3d_read(state, files().ply, false);
}
BENCHMARK(BM_Open3D_PlyRead)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
#endif

}  // namespace

BENCHMARK_MAIN();
