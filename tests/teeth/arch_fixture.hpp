// Test fixtures for the teeth and gum modules: a synthetic labelled arch and the real scans that the
// segmentation can cut cleanly.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "orthoset/io/labels.hpp"
#include "orthoset/io/mesh_io.hpp"
#include "orthoset/mesh/mesh.hpp"
#include "test_support.hpp"

namespace orthoset::test {

/// A synthetic open arch: a height-field gum ridge along a parabolic arch (y = -0.015 x²) with six
/// dome-shaped crowns (FDI 13 12 11 21 22 23 from x = -25 to x = 25 mm, radius 3.8 mm, 5 mm high) and
/// 2.4 mm of gum between neighbouring crowns. Grid spacing `step` mm; occlusal direction +z; labels
/// per vertex (0 = gum). A graph over the xy plane, so it has no self-intersection and one border loop.
struct SyntheticArch {
  Mesh mesh;
  std::vector<int> labels;
  std::vector<Vec3> centres;  ///< crown centres at the gum level (mm)
  std::vector<int> fdi;
};

inline SyntheticArch synthetic_arch(double step = 0.4) {
  SyntheticArch a;
  a.fdi = {13, 12, 11, 21, 22, 23};
  const double radius = 3.8, height = 5.0;
  for (int k = 0; k < 6; ++k) {
    const double x = -25.0 + 10.0 * k;
    a.centres.emplace_back(x, -0.015 * x * x, 0.0);
  }
  const double x0 = -32, x1 = 32, y0 = -24, y1 = 8;
  const int nx = static_cast<int>(std::round((x1 - x0) / step)),
            ny = static_cast<int>(std::round((y1 - y0) / step));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = x0 + i * step, y = y0 + j * step;
      const double ya = -0.015 * x * x;
      double z = 4.0 * std::exp(-(y - ya) * (y - ya) / 30.0);
      int label = 0;
      for (int k = 0; k < 6; ++k) {
        const Vec3& c = a.centres[static_cast<size_t>(k)];
        const double r2 = (x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y());
        if (r2 < radius * radius) {
          z += height * std::sqrt(1.0 - r2 / (radius * radius)) + 0.5;
          label = a.fdi[static_cast<size_t>(k)];
        }
      }
      a.mesh.positions.emplace_back(x, y, z);
      a.labels.push_back(label);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      a.mesh.faces.push_back({v, v + 1, v + nx + 2});
      a.mesh.faces.push_back({v, v + nx + 2, v + nx + 1});
    }
  }
  for (Vec3& c : a.centres) c.z() = 4.0;
  return a;
}

/// Real scans (../shared/data/scans) that are manifold with one border loop and cut cleanly, used by
/// the property tests: two Teeth3DS upper arches, a 3D-IOSSeg lower and a 3D-IOSSeg upper arch.
inline std::vector<std::string> clean_scan_ids() {
  return {"t3ds-013H18FF-upper", "t3ds-3SVY023X-upper", "iosseg-066-lower", "iosseg-022-upper"};
}

struct Scan {
  Mesh mesh;
  std::vector<int> labels;
};
inline Scan load_scan(const std::string& id) {
  Scan s;
  s.mesh = read_mesh(scans_dir() / (id + ".ply"));
  s.labels = read_labels(scans_dir() / (id + ".json")).labels;
  return s;
}

}  // namespace orthoset::test
