// A tiny labelled "arch" for renderer tests: 14 icosphere crowns (FDI 17..11, 21..27) on a parabola
// above a flat gum slab (label 0). Occlusal = +z, anterior = +y (incisors at y = 20), and as an upper
// jaw the patient's left is +x (left = anterior x occlusal), so quadrant 2 lies at x > 0.
#pragma once

#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "test_support.hpp"

namespace orthoset::test {

struct LabelledArch {
  Mesh mesh;
  std::vector<int> labels;       ///< FDI per vertex
  std::vector<int> fdi;          ///< the teeth, in placement order
  std::vector<Vec3> crown_tops;  ///< per tooth: the highest point of its sphere (mm)
};

inline void append(Mesh& dst, const Mesh& src, int label, std::vector<int>& labels) {
  const int offset = dst.num_vertices();
  dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
  for (const Face& f : src.faces) dst.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  labels.insert(labels.end(), src.positions.size(), label);
}

inline LabelledArch labelled_arch() {
  LabelledArch a;
  const double radius = 2.2;
  for (int i = 0; i < 14; ++i) {
    const double t = -1.0 + 2.0 * (i + 0.5) / 14.0;       // -1 (x < 0, patient's right) .. 1
    const int fdi = t < 0 ? 10 + (7 - i) : 20 + (i - 6);  // 17..11 then 21..27
    const Vec3 c(25.0 * t, 20.0 * (1.0 - t * t), 3.0);
    append(a.mesh, icosphere(2, radius, c), fdi, a.labels);
    a.fdi.push_back(fdi);
    a.crown_tops.push_back(c + Vec3(0, 0, radius));
  }
  append(a.mesh, box({-30, -5, -1}, {30, 25, 0.8}), 0, a.labels);
  return a;
}

}  // namespace orthoset::test
