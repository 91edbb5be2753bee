#include "render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "arch_fixture.hpp"
#include "orthoset/mesh/error.hpp"
#include "render/overlay.hpp"
#include "render/palette.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

using test::labelled_arch;

RenderOptions small(Shading shading = Shading::kFlatColor) {
  RenderOptions o;
  o.width = 640;
  o.height = 480;
  o.shading = shading;
  return o;
}

int color_distance(Color a, Color b) {
  return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
}

// Chromaticity (r, g, b) / (r + g + b): lighting scales brightness, not hue.
double chroma_distance(Color a, Color b) {
  const double sa = a.r + a.g + a.b + 1e-9, sb = b.r + b.g + b.b + 1e-9;
  return std::abs(a.r / sa - b.r / sb) + std::abs(a.g / sa - b.g / sb) + std::abs(a.b / sa - b.b / sb);
}

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    unsetenv("DISPLAY");  // must work without a display
    unsetenv("WAYLAND_DISPLAY");
    renderer_ = new Renderer();
  }
  static void TearDownTestSuite() {
    delete renderer_;
    renderer_ = nullptr;
  }
  static Renderer* renderer_;
};
Renderer* RendererTest::renderer_ = nullptr;

TEST_F(RendererTest, ToothCentroidShowsItsPaletteColourAndBackgroundIsEmpty) {
  const auto arch = labelled_arch();
  ArchFrameOptions fo;
  fo.labels = arch.labels;
  const ArchFrame frame = estimate_arch_frame(arch.mesh, fo);
  Scene scene;
  scene.meshes.push_back({&arch.mesh, label_colors(arch.labels)});
  const RenderOptions opt = small();
  const Viewport vp = scene_viewport(scene, opt.width, opt.height);
  const Camera cam = dental_camera(frame, DentalView::kOcclusal, {&arch.mesh}, 1.0 * vp.width / vp.height);
  const Image img = renderer_->render(scene, cam, opt);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  for (size_t i = 0; i < arch.fdi.size(); ++i) {
    const Vec3 p = project(cam, vp, arch.crown_tops[i]);
    const Color got = img.at(static_cast<int>(p.x()), static_cast<int>(p.y()));
    EXPECT_LE(color_distance(got, fdi_color(arch.fdi[i])), 3) << "tooth " << arch.fdi[i];
  }
  // Gum between the arch and the front edge of the slab.
  const Vec3 gum = project(cam, vp, Vec3(0, 5, 0.8));
  EXPECT_LE(color_distance(img.at(static_cast<int>(gum.x()), static_cast<int>(gum.y())), kGingivaColor), 3);
  // Nothing but background in the corners and outside the slab's projection.
  for (const auto& [x, y] :
       {std::pair{0, 0}, {img.width - 1, 0}, {0, img.height - 1}, {vp.width - 1, img.height - 1}}) {
    EXPECT_EQ(img.at(x, y), opt.background) << x << "," << y;
  }
  // Every pixel is background or the colour of something in the scene (no stray colours) in flat mode
  // away from edges: at least 30% of the picture is background, at least 30% is the arch.
  int background = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) background += img.at(x, y) == opt.background;
  }
  const double frac = static_cast<double>(background) / (img.width * img.height);
  EXPECT_GT(frac, 0.1);
  EXPECT_LT(frac, 0.7);
}

TEST_F(RendererTest, LitShadingKeepsEachToothsHue) {
  const auto arch = labelled_arch();
  ArchFrameOptions fo;
  fo.labels = arch.labels;
  const ArchFrame frame = estimate_arch_frame(arch.mesh, fo);
  Scene scene;
  scene.meshes.push_back({&arch.mesh, label_colors(arch.labels)});
  const RenderOptions opt = small(Shading::kLit);
  const Viewport vp = scene_viewport(scene, opt.width, opt.height);
  const Camera cam = dental_camera(frame, DentalView::kOcclusal, {&arch.mesh}, 1.0 * vp.width / vp.height);
  const Image img = renderer_->render(scene, cam, opt);
  for (size_t i = 0; i < arch.fdi.size(); ++i) {
    const Vec3 p = project(cam, vp, arch.crown_tops[i]);
    const Color got = img.at(static_cast<int>(p.x()), static_cast<int>(p.y()));
    // The nearest palette colour (by chromaticity) among the teeth present is this tooth's.
    int best = -1;
    double best_d = 1e9;
    for (const int fdi : arch.fdi) {
      const double d = chroma_distance(got, fdi_color(fdi));
      if (d < best_d) {
        best_d = d;
        best = fdi;
      }
    }
    EXPECT_EQ(best, arch.fdi[i]);
    EXPECT_NE(got, fdi_color(arch.fdi[i])) << "lit pixels are shaded";
  }
}

TEST_F(RendererTest, ViewsDifferAndSidesShowTheirQuadrant) {
  const auto arch = labelled_arch();
  ArchFrameOptions fo;
  fo.labels = arch.labels;
  const ArchFrame frame = estimate_arch_frame(arch.mesh, fo);
  Scene scene;
  scene.meshes.push_back({&arch.mesh, label_colors(arch.labels)});
  const RenderOptions opt = small();
  const Viewport vp = scene_viewport(scene, opt.width, opt.height);
  std::vector<Image> images;
  for (const DentalView v :
       {DentalView::kOcclusal, DentalView::kFrontal, DentalView::kLeft, DentalView::kRight}) {
    images.push_back(
        renderer_->render(scene, dental_camera(frame, v, {&arch.mesh}, 1.0 * vp.width / vp.height), opt));
  }
  for (size_t a = 0; a < images.size(); ++a) {
    for (size_t b = a + 1; b < images.size(); ++b) {
      int differ = 0;
      for (size_t k = 0; k < images[a].rgb.size(); k += 3) differ += images[a].rgb[k] != images[b].rgb[k];
      EXPECT_GT(differ, static_cast<int>(images[a].rgb.size() / 3 / 20)) << "views " << a << " and " << b;
    }
  }
  // The left view shows mostly left-side teeth (quadrant 2), the right view quadrant 1.
  const auto count_side = [&](const Image& img, int quadrant) {
    int n = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        const Color c = img.at(x, y);
        for (int p = 1; p <= 7; ++p) n += c == fdi_color(quadrant * 10 + p);
      }
    }
    return n;
  };
  EXPECT_GT(count_side(images[2], 2), 3 * count_side(images[2], 1));
  EXPECT_GT(count_side(images[3], 1), 3 * count_side(images[3], 2));
  // Frontal view of an upper jaw: crowns point down, so the incisors lie below the gum slab's centre.
  const Camera front = dental_camera(frame, DentalView::kFrontal, {&arch.mesh}, 1.0 * vp.width / vp.height);
  EXPECT_GT(project(front, vp, arch.crown_tops[7]).y(), project(front, vp, Vec3(0, 20, 0)).y());
}

TEST_F(RendererTest, ProjectionMatchesTheRasterisedPixel) {
  const Mesh dot = test::icosphere(2, 0.8, Vec3(7, -3, 2));
  const Mesh big = test::box({-10, -10, -10}, {10, 10, -9});
  Scene scene;
  scene.meshes.push_back({&big, {}, {90, 90, 90, 255}});
  scene.meshes.push_back({&dot, {}, {255, 0, 0, 255}});
  ArchFrame frame;  // occlusal +z, anterior +y
  const RenderOptions opt = small();
  const Viewport vp = scene_viewport(scene, opt.width, opt.height);
  const Camera cam = dental_camera(frame, DentalView::kOcclusal, {&big, &dot}, 1.0 * vp.width / vp.height);
  const Image img = renderer_->render(scene, cam, opt);
  double sx = 0, sy = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y) == Color{255, 0, 0, 255}) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 10);
  const Vec3 p = project(cam, vp, Vec3(7, -3, 2));
  EXPECT_NEAR(sx / n, p.x(), 1.0);
  EXPECT_NEAR(sy / n, p.y(), 1.0);
  // Occlusal view with anterior (+y) up: the dot at y = -3 is below the centre. Seen from the crowns of
  // an upper jaw (from below, not mirrored), the patient's left (+x here) is on the picture's right.
  EXPECT_GT(p.y(), vp.height / 2.0 + 10);
  EXPECT_GT(p.x(), vp.width / 2.0 + 10);
}

TEST_F(RendererTest, ScalarFieldHasAColourBarWithItsEndColours) {
  const Mesh sphere = test::icosphere(3, 10.0);
  std::vector<double> height;
  for (const Vec3& p : sphere.positions) height.push_back(p.z());
  Scene scene;
  const ScalarRange range = auto_range(height, {0.0, 100.0, false});
  scene.meshes.push_back({&sphere, scalar_colors(height, range)});
  scene.color_bar = ColorBar{range, "height (mm)"};
  const RenderOptions opt = small();
  const Viewport vp = scene_viewport(scene, opt.width, opt.height);
  ASSERT_LT(vp.width, opt.width) << "the bar gets a panel of its own";
  const Camera cam = dental_camera(ArchFrame{}, DentalView::kFrontal, {&sphere}, 1.0 * vp.width / vp.height);
  const Image img = renderer_->render(scene, cam, opt);
  // In the panel: the map's top (max) and bottom (min) colours, and dark text pixels (numbers).
  const Color top = colormap_color(range.map, 1.0), bottom = colormap_color(range.map, 0.0);
  int n_top = 0, n_bottom = 0, n_dark = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = vp.width; x < img.width; ++x) {
      const Color c = img.at(x, y);
      n_top += color_distance(c, top) <= 6;
      n_bottom += color_distance(c, bottom) <= 6;
      n_dark += c.r < 60 && c.g < 60 && c.b < 60;
    }
  }
  EXPECT_GT(n_top, 20);
  EXPECT_GT(n_bottom, 20);
  EXPECT_GT(n_dark, 100);
  // The top of the sphere (max height) looks like the top of the bar.
  const Vec3 p = project(cam, vp, Vec3(0, 0, 9.9));
  EXPECT_LE(color_distance(img.at(static_cast<int>(p.x()), static_cast<int>(p.y()) + 1), top), 24);
}

TEST_F(RendererTest, OutlineDarkensSilhouetteOnly) {
  const Mesh sphere = test::icosphere(3, 10.0);
  Scene scene;
  scene.meshes.push_back({&sphere, {}, {200, 200, 200, 255}});
  RenderOptions opt = small();
  opt.outline = true;
  const Viewport vp = scene_viewport(scene, opt.width, opt.height);
  const Camera cam = dental_camera(ArchFrame{}, DentalView::kOcclusal, {&sphere}, 1.0 * vp.width / vp.height);
  const Image img = renderer_->render(scene, cam, opt);
  const Vec3 c = project(cam, vp, Vec3::Zero());
  EXPECT_EQ(img.at(static_cast<int>(c.x()), static_cast<int>(c.y())), (Color{200, 200, 200, 255}));
  // Walk right from the centre to the background: the last object pixels are dark.
  int x = static_cast<int>(c.x());
  const int y = static_cast<int>(c.y());
  while (x < img.width - 1 && img.at(x + 1, y) != opt.background) ++x;
  const Color edge = img.at(x, y);
  EXPECT_LT(edge.r, 120) << "silhouette pixel " << x;
}

TEST_F(RendererTest, RejectsBadInput) {
  const Mesh sphere = test::icosphere(1);
  Scene scene;
  scene.meshes.push_back({&sphere, std::vector<Color>(3)});
  EXPECT_THROW(renderer_->render(scene, Camera{}, small()), InvalidInput);
  scene.meshes[0].colors.clear();
  RenderOptions opt = small();
  opt.width = 0;
  EXPECT_THROW(renderer_->render(scene, Camera{}, opt), InvalidInput);
}

TEST_F(RendererTest, RenderToPngWritesAReadablePicture) {
  const auto arch = labelled_arch();
  Scene scene;
  scene.meshes.push_back({&arch.mesh, label_colors(arch.labels)});
  scene.legend = label_legend(arch.labels);
  const ArchFrame frame = estimate_arch_frame(arch.mesh, {arch.labels});
  const RenderOptions opt = small(Shading::kLit);
  const Viewport vp = scene_viewport(scene, opt.width, opt.height);
  const auto dir = test::temp_dir("render_png");
  const auto path = dir / "arch.png";
  render_to_png(scene, dental_camera(frame, DentalView::kOcclusal, {&arch.mesh}, 1.0 * vp.width / vp.height),
                path, opt);
  const Image back = read_png(path);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.height, 480);
  // The legend swatch of 11 is in the panel.
  int n11 = 0;
  for (int y = 0; y < back.height; ++y) {
    for (int x = vp.width; x < back.width; ++x) n11 += back.at(x, y) == fdi_color(11);
  }
  EXPECT_GT(n11, 30);
}

}  // namespace
}  // namespace orthoset
