// What to draw: meshes with their colours, and the overlays (colour bar, label legend).
//
// A SceneMesh points at a Mesh owned by the caller (it must outlive the render call). Its colour is,
// in order of precedence: `colors` (one per vertex), the mesh's own per-vertex colours, `uniform`.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "orthoset/mesh/mesh.hpp"
#include "render/palette.hpp"

namespace orthoset {

struct SceneMesh {
  SceneMesh() = default;
  explicit(false) SceneMesh(const Mesh* m, std::vector<Color> c = {}, Color u = kPlasterColor)
      : mesh(m), colors(std::move(c)), uniform(u) {}
  const Mesh* mesh = nullptr;
  std::vector<Color> colors;      ///< empty or one per vertex
  Color uniform = kPlasterColor;  ///< used when neither `colors` nor mesh->colors is set
};

/// A vertical colour bar with tick values, drawn at the right edge of the picture.
struct ColorBar {
  ScalarRange range;
  std::string title;  ///< e.g. "mean curvature (1/mm)"
  int ticks = 5;      ///< number of labelled values, ends included (>= 2)
};

/// One swatch of the label legend ("11", colour).
struct LegendEntry {
  std::string text;
  Color color;
};

struct Scene {
  std::vector<SceneMesh> meshes;
  std::optional<ColorBar> color_bar;
  std::vector<LegendEntry> legend;  ///< empty = no legend
  std::string caption;              ///< optional text at the top-left corner
};

/// Legend entries for the FDI labels that occur in `labels` (ascending, gingiva first).
std::vector<LegendEntry> label_legend(const std::vector<int>& labels);

}  // namespace orthoset
