// Headless OpenGL rendering of a Scene into an Image, with no display and no GPU needed.
//
// The Renderer owns an OpenGL 3.3 core context on Mesa's EGL "surfaceless" platform (software
// rasterisation by llvmpipe when there is no GPU; a GPU driver when there is one) and an offscreen
// framebuffer (multisampled when RenderOptions::samples > 1); it keeps both between calls, so
// rendering many pictures pays the context set-up (~tens of ms) and the first frame's shader
// compilation once. It is not thread-safe: use one Renderer per thread.
// The meshes are drawn by SceneDrawer (scene_drawer.hpp: shading, and the code the GUI reuses in its
// own context); `Shading::kFlatColor` draws exact vertex colours (pixel tests, label maps). The outline
// darkens pixels where the depth jumps (silhouettes, interdental gaps) and where the object meets the
// background.
#pragma once

#include <filesystem>
#include <memory>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/scene.hpp"
#include "render/scene_drawer.hpp"

namespace orthoset {

struct RenderOptions {
  int width = 1600;   ///< px
  int height = 1200;  ///< px
  int samples = 1;    ///< multisample anti-aliasing: 4 looks best, costs ~0.3-0.4 s more CPU in llvmpipe
  /// With samples == 1: soften the stair steps afterwards instead (render/edge_smoothing.hpp).
  bool smooth_edges = true;
  Color background = {255, 255, 255, 255};
  Shading shading = Shading::kLit;
  bool outline = false;
  Color outline_color = {35, 35, 35, 255};
  double outline_depth_jump = 1.5;  ///< mm: a depth step larger than this between neighbours is an edge
  int outline_width = 0;            ///< px; 0 = one pixel per 800 px of picture width (at least 1)
};

class Renderer {
 public:
  /// Creates the context. Throws Error when no EGL/OpenGL 3.3 context can be made (message says why).
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws the meshes of `scene` seen by `camera` into scene_viewport(scene, width, height), then the
  /// overlays. Throws InvalidInput for a bad size (1..16384 px) or colour arrays of the wrong length.
  Image render(const Scene& scene, const Camera& camera, const RenderOptions& options = {});

  /// "llvmpipe (LLVM 15.0.6, 256 bits)" or the GPU's name.
  std::string gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One picture in one line: a Renderer made for the call, its render(), write_png().
void render_to_png(const Scene& scene, const Camera& camera, const std::filesystem::path& path,
                   const RenderOptions& options = {});

}  // namespace orthoset
