// Draws a Scene's meshes with Orthoset's shading into the framebuffer bound in the CURRENT OpenGL 3.3
// core context: the part of the renderer the GUI reuses in its window's context, while Renderer
// (renderer.hpp) wraps it with an offscreen EGL context, framebuffer, read-back and overlays.
//
// Shading: per-vertex colours, smooth vertex normals, a key light from the upper left and a fill light
// from the camera, a weak specular highlight; back faces (the inside of an open scan) are drawn darker
// and greyed. Shading::kFlatColor draws exact vertex colours without lighting.
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera.hpp"
#include "render/scene.hpp"

namespace orthoset {

enum class Shading { kLit, kFlatColor };

class SceneDrawer {
 public:
  /// Compiles the shader program in the current context. Throws Error when it does not compile.
  SceneDrawer();
  /// Deletes the program; the context it was made in must be current.
  ~SceneDrawer();
  SceneDrawer(const SceneDrawer&) = delete;
  SceneDrawer& operator=(const SceneDrawer&) = delete;

  /// Draws the meshes (depth-tested, no clearing) into `viewport` of the bound framebuffer, whose
  /// height is `framebuffer_height` px (picture coordinates, y down, as in camera.hpp). Uploads the
  /// meshes on every call (~20 ms for 300k triangles). Preconditions as Renderer::render checks them.
  void draw(const Scene& scene, const Camera& camera, const Viewport& viewport, int framebuffer_height,
            Shading shading);

 private:
  unsigned program_ = 0;
  int u_mvp_ = -1, u_view_ = -1, u_lit_ = -1;
  struct Vertex {
    float position[3];
    float normal[3];
    std::uint8_t color[4];
  };
  std::vector<Vertex> vertices_;  // scratch, reused between calls
};

}  // namespace orthoset
