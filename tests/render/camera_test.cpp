#include "render/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "arch_fixture.hpp"
#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/error.hpp"
#include "test_support.hpp"

namespace orthoset {
namespace {

Vec3 vec(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

TEST(ArchFrame, LabelledFixtureGivesTheConstructedAxes) {
  const auto arch = test::labelled_arch();
  ArchFrameOptions o;
  o.labels = arch.labels;
  const ArchFrame f = estimate_arch_frame(arch.mesh, o);
  EXPECT_TRUE(f.from_labels);
  EXPECT_EQ(f.jaw, Jaw::kUpper);
  EXPECT_GT(f.occlusal.dot(Vec3::UnitZ()), 0.99);
  EXPECT_GT(f.anterior.dot(Vec3::UnitY()), 0.99);
  EXPECT_GT(f.left.dot(Vec3::UnitX()), 0.99);
  EXPECT_NEAR(f.occlusal.dot(f.anterior), 0.0, 1e-9);
  EXPECT_NEAR(f.left.dot(f.anterior), 0.0, 1e-9);
}

TEST(ArchFrame, LabelFreeEstimateOnAnOpenArch) {
  // The fixture's crowns without the slab's underside: an open surface facing +z.
  auto arch = test::labelled_arch();
  Mesh open = arch.mesh;
  std::vector<Face> kept;
  for (const Face& fc : open.faces) {
    const Vec3 n =
        (open.positions[static_cast<size_t>(fc[1])] - open.positions[static_cast<size_t>(fc[0])])
            .cross(open.positions[static_cast<size_t>(fc[2])] - open.positions[static_cast<size_t>(fc[0])]);
    if (n.z() > -1e-9) kept.push_back(fc);  // drop downward faces (sphere bottoms, slab base)
  }
  open.faces = kept;
  for (const Jaw jaw : {Jaw::kUpper, Jaw::kLower}) {
    ArchFrameOptions o;
    o.jaw = jaw;
    const ArchFrame f = estimate_arch_frame(open, o);
    EXPECT_FALSE(f.from_labels);
    EXPECT_GT(f.occlusal.dot(Vec3::UnitZ()), 0.95);
    EXPECT_GT(f.anterior.dot(Vec3::UnitY()), 0.95);
    // Upper: left = anterior x occlusal = +x; lower: occlusal x anterior = -x.
    EXPECT_GT(f.left.dot(Vec3::UnitX()) * (jaw == Jaw::kUpper ? 1 : -1), 0.95);
  }
  ArchFrameOptions flip;
  flip.flip_occlusal = true;
  EXPECT_LT(estimate_arch_frame(open, flip).occlusal.dot(Vec3::UnitZ()), -0.95);
}

TEST(ArchFrame, RejectsMismatchedLabels) {
  const auto arch = test::labelled_arch();
  ArchFrameOptions o;
  o.labels = {1, 2, 3};
  EXPECT_THROW(estimate_arch_frame(arch.mesh, o), InvalidInput);
  EXPECT_THROW(estimate_arch_frame(Mesh{}), InvalidInput);
  EXPECT_THROW(parse_dental_view("top"), InvalidInput);
  EXPECT_EQ(parse_dental_view("left"), DentalView::kLeft);
}

TEST(DentalCamera, FramesEveryVertexInsideTheViewport) {
  const auto arch = test::labelled_arch();
  const Viewport vp{0, 0, 400, 300};
  for (const DentalView v :
       {DentalView::kOcclusal, DentalView::kFrontal, DentalView::kLeft, DentalView::kRight}) {
    const Camera cam = dental_camera(ArchFrame{}, v, {&arch.mesh}, 400.0 / 300.0);
    for (const Vec3& p : arch.mesh.positions) {
      const Vec3 q = project(cam, vp, p);
      EXPECT_GE(q.x(), 0.0);
      EXPECT_LE(q.x(), 400.0);
      EXPECT_GE(q.y(), 0.0);
      EXPECT_LE(q.y(), 300.0);
      EXPECT_GT(q.z(), cam.near_distance);
      EXPECT_LT(q.z(), cam.far_distance);
    }
  }
}

// On every labelled real scan: the frame from the labels matches the axes the data set measured
// (index.json side_check), and the label-free estimate (jaw known) agrees with it on most scans.
TEST(ArchFrame, RealScansLabelledAndLabelFree) {
  ORTHOSET_REQUIRE_SHARED_DATA();
  std::ifstream in(test::shared_dir() / "data" / "index.json");
  const auto index = nlohmann::json::parse(in);
  int scans = 0, labelled_ok = 0, occlusal_ok = 0, anterior_ok = 0, both_ok = 0;
  std::string misses;
  for (const auto& entry : index["files"]) {
    if (!entry.value("labeled", false) || !entry.contains("side_check")) continue;
    const std::string id = entry["id"];
    const auto ply = test::scans_dir() / (id + ".ply");
    if (!std::filesystem::exists(ply)) continue;
    const Mesh mesh = read_mesh(ply);
    const ToothLabels labels = read_labels(test::scans_dir() / (id + ".json"));
    const auto& axes = entry["side_check"]["axes"];
    ArchFrameOptions o;
    o.labels = labels.labels;
    const ArchFrame lf = estimate_arch_frame(mesh, o);
    ++scans;
    // index.json's occlusal is the teeth-minus-gum centroid direction, tilted by the palate on some
    // scans (up to ~50 degrees from the tooth-plane normal used here): only its side is compared.
    const bool lab = lf.occlusal.dot(vec(axes["occlusal"])) > 0.5 &&
                     lf.anterior.dot(vec(axes["anterior"])) > 0.9 &&
                     lf.left.dot(-vec(axes["patient_right"])) > 0.5;
    labelled_ok += lab;
    EXPECT_TRUE(lab) << id << " occ " << lf.occlusal.dot(vec(axes["occlusal"])) << " ant "
                     << lf.anterior.dot(vec(axes["anterior"])) << " left "
                     << lf.left.dot(-vec(axes["patient_right"]));
    ArchFrameOptions free;
    free.jaw = labels.jaw;
    const ArchFrame gf = estimate_arch_frame(mesh, free);
    const bool occ = gf.occlusal.dot(lf.occlusal) > 0.8;
    const bool ant = gf.anterior.dot(lf.anterior) > 0.8;
    occlusal_ok += occ;
    anterior_ok += ant;
    both_ok += occ && ant;
    if (!(occ && ant)) misses += " " + id;
  }
  ASSERT_GT(scans, 100);
  std::cout << "label-free frame vs labels: occlusal " << occlusal_ok << "/" << scans << ", anterior "
            << anterior_ok << "/" << scans << ", both " << both_ok << "/" << scans << "; misses:" << misses
            << "\n";
  EXPECT_EQ(labelled_ok, scans);
  EXPECT_GE(both_ok, scans * 9 / 10);
}

}  // namespace
}  // namespace orthoset
