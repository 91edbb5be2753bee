// `orthoset render` end to end: the program run without a display, its PNG read back and checked.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "arch_fixture.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "render/image.hpp"
#include "render/palette.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

struct Case {
  std::filesystem::path dir, mesh, labels;
};

Case write_case(const std::string& name) {
  Case c;
  c.dir = test::temp_dir(name);
  const auto arch = test::labelled_arch();
  c.mesh = c.dir / "arch.ply";
  c.labels = c.dir / "arch.json";
  write_mesh(arch.mesh, c.mesh);
  ToothLabels l;
  l.id_patient = "fixture";
  l.jaw = Jaw::kUpper;
  l.labels = arch.labels;
  write_labels(l, c.labels);
  return c;
}

int run(const std::string& args, std::string* out) {
  return test::run_command(
      "env -u DISPLAY -u WAYLAND_DISPLAY " + test::cli_path().string() + " render " + args, out);
}

int count(const Image& img, Color c, int x0 = 0) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = x0; x < img.width; ++x) n += img.at(x, y) == c;
  }
  return n;
}

TEST(CmdRender, LabelsGiveEveryToothItsPaletteColour) {
  const Case c = write_case("cmd_render_labels");
  std::string out;
  const auto png = c.dir / "occlusal.png";
  ASSERT_EQ(run(c.mesh.string() + " --labels " + c.labels.string() +
                    " --flat --no-legend --size 640x480 --json -o " + png.string(),
                &out),
            0)
      << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["view"], "occlusal");
  EXPECT_EQ(j["jaw"], "upper");
  EXPECT_TRUE(j["frame_from_labels"].get<bool>());
  const Image img = read_png(png);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  const auto arch = test::labelled_arch();
  for (const int fdi : arch.fdi) EXPECT_GT(count(img, fdi_color(fdi)), 100) << fdi;
  EXPECT_GT(count(img, kGingivaColor), 10000);
  EXPECT_EQ(img.at(0, 0), (Color{255, 255, 255, 255}));
  EXPECT_EQ(img.at(639, 479), (Color{255, 255, 255, 255}));
}

TEST(CmdRender, ViewsDifferAndScalarFieldsGetAColourBar) {
  const Case c = write_case("cmd_render_views");
  std::string out;
  std::vector<Image> images;
  for (const std::string v : {"occlusal", "frontal", "left", "right"}) {
    const auto png = c.dir / (v + ".png");
    ASSERT_EQ(run(c.mesh.string() + " --labels " + c.labels.string() + " --size 320x240 --outline --view " +
                      v + " -o " + png.string(),
                  &out),
              0)
        << out;
    images.push_back(read_png(png));
  }
  for (size_t a = 0; a < images.size(); ++a) {
    for (size_t b = a + 1; b < images.size(); ++b) EXPECT_NE(images[a].rgb, images[b].rgb) << a << " " << b;
  }
  const auto png = c.dir / "height.png";
  ASSERT_EQ(run(c.mesh.string() + " --scalar height --size 640x480 -o " + png.string(), &out), 0) << out;
  const Image img = read_png(png);
  // The bar's ends (viridis) appear in the right-hand panel: at least one full row of the bar each.
  EXPECT_GT(count(img, colormap_color(ColorMap::kViridis, 1.0), 480), 10);
  EXPECT_GT(count(img, colormap_color(ColorMap::kViridis, 0.0), 480), 10);
}

TEST(CmdRender, ScalarFieldFromAFileAndBadInputs) {
  const Case c = write_case("cmd_render_bad");
  const auto arch = test::labelled_arch();
  {
    std::ofstream f(c.dir / "field.txt");
    for (const Vec3& p : arch.mesh.positions) f << p.x() << "\n";
  }
  std::string out;
  EXPECT_EQ(run(c.mesh.string() + " --scalar " + (c.dir / "field.txt").string() + " --size 320x240 -o " +
                    (c.dir / "f.png").string(),
                &out),
            0)
      << out;
  {
    std::ofstream f(c.dir / "short.json");
    f << "[1, 2, 3]";
  }
  EXPECT_EQ(run(c.mesh.string() + " --scalar " + (c.dir / "short.json").string() + " -o " +
                    (c.dir / "g.png").string(),
                &out),
            3);
  EXPECT_NE(out.find("short.json"), std::string::npos) << out;
  // Labels of another mesh: exit 3, both files named, no picture left behind.
  ToothLabels wrong;
  wrong.labels = {0, 0, 11};
  write_labels(wrong, c.dir / "wrong.json");
  EXPECT_EQ(run(c.mesh.string() + " --labels " + (c.dir / "wrong.json").string() + " -o " +
                    (c.dir / "w.png").string(),
                &out),
            3);
  EXPECT_NE(out.find("wrong.json"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(c.dir / "w.png"));
  EXPECT_EQ(run(c.mesh.string() + " --view top -o " + (c.dir / "v.png").string(), &out), 2);
  // An unwritable output: exit 3 naming it. A bad --range: exit 3.
  EXPECT_EQ(run(c.mesh.string() + " -o " + (c.dir / "no_dir" / "x.png").string(), &out), 3);
  EXPECT_NE(out.find("no_dir"), std::string::npos) << out;
  EXPECT_EQ(run(c.mesh.string() + " --scalar height --range 5,1 -o " + (c.dir / "r.png").string(), &out), 3);
  EXPECT_EQ(run((c.dir / "missing.ply").string() + " -o " + (c.dir / "m.png").string(), &out), 2);
  EXPECT_EQ(run(c.mesh.string() + " --size 12 -o " + (c.dir / "s.png").string(), &out), 3);
}

TEST(CmdRender, SeveralMeshesInOnePicture) {
  const Case c = write_case("cmd_render_multi");
  Mesh ball = test::icosphere(3, 4.0, Vec3(0, 10, 12));
  write_mesh(ball, c.dir / "ball.ply");
  std::string out;
  const auto png = c.dir / "both.png";
  ASSERT_EQ(run(c.mesh.string() + " " + (c.dir / "ball.ply").string() + " --labels " + c.labels.string() +
                    " --flat --no-legend --view frontal --size 400x300 -o " + png.string(),
                &out),
            0)
      << out;
  const Image img = read_png(png);
  EXPECT_GT(count(img, kPlasterColor), 200);  // the ball, in the default colour
  EXPECT_GT(count(img, fdi_color(11)), 20);
}

}  // namespace
}  // namespace orthoset
