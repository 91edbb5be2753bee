#include "render/renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"
#include "render/edge_smoothing.hpp"
#include "render/overlay.hpp"
#include "render/scene_drawer.hpp"

namespace orthoset {
namespace {

std::string egl_error_text(EGLint code) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04X", static_cast<unsigned>(code));
  return buf;
}

}  // namespace

struct Renderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::unique_ptr<SceneDrawer> drawer;
  // Framebuffers, remade when size or sample count change.
  int fb_width = 0, fb_height = 0, fb_samples = 0;
  GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0;
  GLuint fbo = 0, color = 0, depth = 0;
  std::vector<std::uint8_t> pixels;
  std::vector<float> depths, row_max, far_max;

  void make_current() const {
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      throw Error("Cannot make the renderer's OpenGL context current (EGL error " +
                  egl_error_text(eglGetError()) + ").");
    }
  }

  void release_framebuffers() {
    const GLuint fbos[] = {ms_fbo, fbo};
    const GLuint rbs[] = {ms_color, ms_depth, color, depth};
    glDeleteFramebuffers(2, fbos);
    glDeleteRenderbuffers(4, rbs);
    ms_fbo = ms_color = ms_depth = fbo = color = depth = 0;
  }

  void ensure_framebuffers(int w, int h, int samples) {
    if (w == fb_width && h == fb_height && samples == fb_samples && fbo != 0) return;
    release_framebuffers();
    const auto make = [](GLuint* fb, GLuint* c, GLuint* d, int width, int height, int s) {
      glGenFramebuffers(1, fb);
      glBindFramebuffer(GL_FRAMEBUFFER, *fb);
      glGenRenderbuffers(1, c);
      glBindRenderbuffer(GL_RENDERBUFFER, *c);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *c);
      glGenRenderbuffers(1, d);
      glBindRenderbuffer(GL_RENDERBUFFER, *d);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, *d);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw Error("The renderer cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                    " offscreen framebuffer.");
      }
    };
    if (samples > 1) make(&ms_fbo, &ms_color, &ms_depth, w, h, samples);
    make(&fbo, &color, &depth, w, h, 0);
    fb_width = w;
    fb_height = h;
    fb_samples = samples;
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) throw Error("EGL lacks eglGetPlatformDisplayEXT: install Mesa's libegl1-mesa.");
  impl_->display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (impl_->display == EGL_NO_DISPLAY || !eglInitialize(impl_->display, &major, &minor)) {
    throw Error("Cannot open Mesa's surfaceless EGL display (EGL error " + egl_error_text(eglGetError()) +
                "): install libegl-mesa0 and libgl1-mesa-dri.");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw Error("EGL cannot bind the desktop OpenGL API.");
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  eglChooseConfig(impl_->display, config_attribs, &config, 1, &count);
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  impl_->context = eglCreateContext(impl_->display, count > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                                    context_attribs);
  if (impl_->context == EGL_NO_CONTEXT) {
    const EGLint err = eglGetError();
    eglTerminate(impl_->display);
    throw Error("Cannot create an OpenGL 3.3 core context (EGL error " + egl_error_text(err) + ").");
  }
  impl_->make_current();
  impl_->drawer = std::make_unique<SceneDrawer>();
}

Renderer::~Renderer() {
  if (!impl_ || impl_->display == EGL_NO_DISPLAY) return;
  if (impl_->context != EGL_NO_CONTEXT &&
      eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context)) {
    impl_->release_framebuffers();
    impl_->drawer.reset();
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
  eglTerminate(impl_->display);
}

std::string Renderer::gl_renderer() const {
  impl_->make_current();
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

Image Renderer::render(const Scene& scene, const Camera& camera, const RenderOptions& options) {
  if (options.width < 1 || options.height < 1 || options.width > 16384 || options.height > 16384) {
    throw InvalidInput("Picture size " + std::to_string(options.width) + "x" +
                       std::to_string(options.height) + " is out of range (1..16384 px).");
  }
  for (const SceneMesh& item : scene.meshes) {
    if (!item.mesh) throw InvalidInput("A scene mesh has no mesh.");
    if (!item.colors.empty() && item.colors.size() != item.mesh->positions.size()) {
      throw InvalidInput("A scene mesh has " + std::to_string(item.colors.size()) + " colours for " +
                         std::to_string(item.mesh->positions.size()) + " vertices.");
    }
  }
  Impl& g = *impl_;
  g.make_current();
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const int samples = std::clamp(options.samples, 1, std::max(max_samples, 1));
  const int w = options.width, h = options.height;
  g.ensure_framebuffers(w, h, samples > 1 ? samples : 0);
  const GLuint draw_fbo = samples > 1 ? g.ms_fbo : g.fbo;
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
  glViewport(0, 0, w, h);
  glClearColor(options.background.r / 255.0f, options.background.g / 255.0f, options.background.b / 255.0f,
               1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  const Viewport vp = scene_viewport(scene, w, h);
  if (samples > 1) glEnable(GL_MULTISAMPLE);
  g.drawer->draw(scene, camera, vp, h, options.shading);
  const double n = camera.near_distance, fa = camera.far_distance;

  if (samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, g.ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    if (options.outline) glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  g.pixels.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, g.pixels.data());
  if (options.outline) {
    g.depths.resize(static_cast<size_t>(w) * static_cast<size_t>(h));
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, g.depths.data());
  }
  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    throw Error("OpenGL reported error " + std::to_string(err) + " while rendering.");
  }

  Image image(w, h, options.background);
  const size_t stride = static_cast<size_t>(w) * 3;
  for (int y = 0; y < h; ++y) {  // GL rows run bottom-up
    std::memcpy(image.rgb.data() + static_cast<size_t>(y) * stride,
                g.pixels.data() + static_cast<size_t>(h - 1 - y) * stride, stride);
  }

  if (options.outline) {
    // A pixel is on an edge when the farthest depth within `radius` px lies more than the threshold
    // behind it (or is background). The neighbourhood maximum is a separable max filter.
    const int radius = options.outline_width > 0 ? options.outline_width : std::max(1, w / 800);
    const float depth_range = static_cast<float>(fa - n);
    const size_t W = static_cast<size_t>(w);
    g.far_max.resize(g.depths.size());
    g.row_max.resize(g.depths.size());
    const float inf = std::numeric_limits<float>::infinity();
    for (auto& d : g.depths) d = d >= 1.0f ? inf : d * depth_range;  // mm from the near plane
    for (int y = 0; y < h; ++y) {
      const float* row = g.depths.data() + static_cast<size_t>(y) * W;
      float* out = g.row_max.data() + static_cast<size_t>(y) * W;
      for (int x = 0; x < w; ++x) {
        float m = row[x];
        for (int k = std::max(x - radius, 0); k <= std::min(x + radius, w - 1); ++k) m = std::max(m, row[k]);
        out[x] = m;
      }
    }
    for (int y = 0; y < h; ++y) {
      float* out = g.far_max.data() + static_cast<size_t>(y) * W;
      for (int x = 0; x < w; ++x) out[x] = g.row_max[static_cast<size_t>(y) * W + static_cast<size_t>(x)];
      for (int k = std::max(y - radius, 0); k <= std::min(y + radius, h - 1); ++k) {
        const float* in = g.row_max.data() + static_cast<size_t>(k) * W;
        for (int x = 0; x < w; ++x) out[x] = std::max(out[x], in[x]);
      }
    }
    const double jump_mm = options.outline_depth_jump;
    for (int gy = 0; gy < h; ++gy) {  // GL rows run bottom-up
      const int y = h - 1 - gy;
      for (int x = vp.x; x < vp.x + vp.width; ++x) {
        const size_t i = static_cast<size_t>(gy) * W + static_cast<size_t>(x);
        const float z = g.depths[i];
        if (z == inf) continue;
        const double jump = static_cast<double>(g.far_max[i]) - z;
        if (jump > jump_mm)
          image.blend(x, y, options.outline_color,
                      std::isinf(jump) ? 0.9 : std::min(0.9, 0.45 * jump / jump_mm));
      }
    }
  }
  if (samples == 1 && options.smooth_edges && options.shading == Shading::kLit) smooth_edges(image, vp);
  draw_overlays(image, scene);
  return image;
}

void render_to_png(const Scene& scene, const Camera& camera, const std::filesystem::path& path,
                   const RenderOptions& options) {
  write_png(Renderer().render(scene, camera, options), path);
}

}  // namespace orthoset
