// Renders of real labelled scans (../shared/data; skipped without it): the colour at each tooth's
// projected centre is that tooth's palette colour. Nothing rendered here is kept.
#include <gtest/gtest.h>

#include <map>

#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

TEST(ScanRender, ToothCentresShowTheirPaletteColour) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  unsetenv("DISPLAY");
  const std::vector<std::string> ids = {"t3ds-013H18FF-upper", "alsh-001C-upper", "iosseg-019-lower",
                                        "iosseg-080-upper", "t3ds-J1A5FRQN-lower"};
  Renderer renderer;
  RenderOptions opt;
  opt.width = 800;
  opt.height = 600;
  opt.shading = Shading::kFlatColor;
  int teeth = 0, hits = 0;
  for (const auto& id : ids) {
    const auto ply = test::scans_dir() / (id + ".ply");
    if (!std::filesystem::exists(ply)) continue;
    const Mesh mesh = read_mesh(ply);
    const ToothLabels labels = read_labels(test::scans_dir() / (id + ".json"));
    ArchFrameOptions fo;
    fo.labels = labels.labels;
    const ArchFrame frame = estimate_arch_frame(mesh, fo);
    Scene scene;
    scene.meshes.push_back({&mesh, label_colors(labels.labels)});
    const Viewport vp = scene_viewport(scene, opt.width, opt.height);
    const Camera cam = dental_camera(frame, DentalView::kOcclusal, {&mesh}, 1.0 * vp.width / vp.height);
    const Image img = renderer.render(scene, cam, opt);
    // Per tooth: its projected centre, then the tooth vertex nearest to it among its upper half.
    std::map<int, std::vector<int>> verts;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (labels.labels[static_cast<size_t>(v)] != 0)
        verts[labels.labels[static_cast<size_t>(v)]].push_back(v);
    }
    for (const auto& [fdi, vs] : verts) {
      if (vs.size() < 30) continue;
      Vec3 c = Vec3::Zero();
      double lo = 1e9, hi = -1e9;
      for (const int v : vs) {
        c += project(cam, vp, mesh.positions[static_cast<size_t>(v)]);
        const double h = mesh.positions[static_cast<size_t>(v)].dot(frame.occlusal);
        lo = std::min(lo, h);
        hi = std::max(hi, h);
      }
      c /= static_cast<double>(vs.size());
      int best = vs[0];
      double best_d = 1e18;
      for (const int v : vs) {
        if (mesh.positions[static_cast<size_t>(v)].dot(frame.occlusal) < 0.5 * (lo + hi)) continue;
        const Vec3 q = project(cam, vp, mesh.positions[static_cast<size_t>(v)]);
        const double d = (q - c).head<2>().squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = v;
        }
      }
      const Vec3 q = project(cam, vp, mesh.positions[static_cast<size_t>(best)]);
      int agree = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          agree += img.at(static_cast<int>(q.x()) + dx, static_cast<int>(q.y()) + dy) == fdi_color(fdi);
        }
      }
      ++teeth;
      hits += agree >= 5;
      EXPECT_GE(agree, 5) << id << " tooth " << fdi;
    }
  }
  ASSERT_GT(teeth, 40);
  EXPECT_GE(hits, teeth * 95 / 100) << hits << "/" << teeth;
}

}  // namespace
}  // namespace orthoset
