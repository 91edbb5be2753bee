// The 2D overlays drawn onto a rendered picture: colour bar with numbers, label legend, caption, and
// the layout that keeps them beside the meshes rather than on top.
#pragma once

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/scene.hpp"

namespace orthoset {

/// Font scale for a picture of this height: round(height / 400), at least 1 (600 px: 2, 1200 px: 3).
int overlay_text_scale(int image_height);

/// The part of a width x height picture the meshes are drawn into: all of it, less a panel at the right
/// when the scene has a colour bar or a legend.
Viewport scene_viewport(const Scene& scene, int width, int height);

/// Draws the colour bar, the legend and the caption of `scene` into `image` (outside scene_viewport).
void draw_overlays(Image& image, const Scene& scene);

/// Tick label text for value v on a bar spanning `span` (3 significant digits of the span).
std::string format_tick(double v, double span);

}  // namespace orthoset
