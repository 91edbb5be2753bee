#include "render/scene_drawer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <array>
#include <cstddef>
#include <string>

#include "orthoset/mesh/error.hpp"
#include "orthoset/mesh/measures.hpp"

namespace orthoset {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_mvp;
uniform mat3 u_view;
out vec3 v_normal;
out vec3 v_color;
void main() {
  gl_Position = u_mvp * vec4(a_position, 1.0);
  v_normal = u_view * a_normal;
  v_color = a_color.rgb;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec3 v_color;
uniform int u_lit;
out vec4 frag_color;
void main() {
  if (u_lit == 0) { frag_color = vec4(v_color, 1.0); return; }
  vec3 n = length(v_normal) > 1e-8 ? normalize(v_normal) : vec3(0.0, 0.0, 1.0);  // isolated vertices
  vec3 base = v_color;
  if (!gl_FrontFacing) { n = -n; base = mix(base, vec3(0.55), 0.6) * 0.7; }
  // View space: the camera looks down -z, so +z points at the viewer.
  vec3 key = normalize(vec3(-0.45, 0.55, 0.70));
  vec3 view = vec3(0.0, 0.0, 1.0);
  float diffuse = max(dot(n, key), 0.0);
  float fill = max(n.z, 0.0);
  float spec = pow(max(dot(n, normalize(key + view)), 0.0), 48.0);
  vec3 c = base * (0.22 + 0.55 * diffuse + 0.33 * fill) + vec3(0.16 * spec);
  frag_color = vec4(min(c, vec3(1.0)), 1.0);
}
)";

GLuint compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::array<char, 2048> log{};
    glGetShaderInfoLog(s, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteShader(s);
    throw Error(std::string("The renderer's shader does not compile: ") + log.data());
  }
  return s;
}

}  // namespace

SceneDrawer::SceneDrawer() {
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program_ = glCreateProgram();
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    glDeleteProgram(program_);
    throw Error("The renderer's shader program does not link.");
  }
  u_mvp_ = glGetUniformLocation(program_, "u_mvp");
  u_view_ = glGetUniformLocation(program_, "u_view");
  u_lit_ = glGetUniformLocation(program_, "u_lit");
}

SceneDrawer::~SceneDrawer() {
  if (program_) glDeleteProgram(program_);
}

void SceneDrawer::draw(const Scene& scene, const Camera& camera, const Viewport& vp, int framebuffer_height,
                       Shading shading) {
  glViewport(vp.x, framebuffer_height - vp.y - vp.height, vp.width, vp.height);  // GL's origin: bottom-left
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);

  // View matrix rows: right, up, -forward (camera looks down -z); positions are sent relative to the
  // target so that float keeps micrometre precision far from the origin.
  const Vec3 r = camera.right(), u = camera.up, f = camera.forward;
  const double aspect = static_cast<double>(vp.width) / vp.height;
  const double sx = 1.0 / (camera.half_height * aspect), sy = 1.0 / camera.half_height;
  const double n = camera.near_distance, fa = camera.far_distance;
  // Ortho depth: z_eye = -(eye_distance + d.f) ; ndc = (-2 z_eye - (fa + n)) / (fa - n).
  const double dz = 2.0 / (fa - n);
  const double dz0 = (2.0 * camera.eye_distance - (fa + n)) / (fa - n);
  // Column-major MVP.
  std::array<float, 16> mvp{};
  for (int k = 0; k < 3; ++k) {
    mvp[static_cast<size_t>(k * 4 + 0)] = static_cast<float>(sx * r[k]);
    mvp[static_cast<size_t>(k * 4 + 1)] = static_cast<float>(sy * u[k]);
    mvp[static_cast<size_t>(k * 4 + 2)] = static_cast<float>(dz * f[k]);
  }
  mvp[12] = 0.0f;
  mvp[13] = 0.0f;
  mvp[14] = static_cast<float>(dz0);
  mvp[15] = 1.0f;
  std::array<float, 9> view{};  // rows right, up, -forward -> column-major
  for (int k = 0; k < 3; ++k) {
    view[static_cast<size_t>(k * 3 + 0)] = static_cast<float>(r[k]);
    view[static_cast<size_t>(k * 3 + 1)] = static_cast<float>(u[k]);
    view[static_cast<size_t>(k * 3 + 2)] = static_cast<float>(-f[k]);
  }
  glUseProgram(program_);
  glUniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp.data());
  glUniformMatrix3fv(u_view_, 1, GL_FALSE, view.data());
  glUniform1i(u_lit_, shading == Shading::kLit ? 1 : 0);

  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  for (const SceneMesh& item : scene.meshes) {
    const Mesh& mesh = *item.mesh;
    if (mesh.faces.empty()) continue;
    const std::vector<Vec3> normals = mesh.has_normals() ? mesh.normals : vertex_normals(mesh);
    const std::vector<Color>& colors = !item.colors.empty() ? item.colors : mesh.colors;
    vertices_.resize(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      Vertex& v = vertices_[i];
      const Vec3 p = mesh.positions[i] - camera.target;
      for (int k = 0; k < 3; ++k) {
        v.position[k] = static_cast<float>(p[k]);
        v.normal[k] = static_cast<float>(normals[i][k]);
      }
      const Color c = colors.empty() ? item.uniform : colors[i];
      v.color[0] = c.r;
      v.color[1] = c.g;
      v.color[2] = c.b;
      v.color[3] = 255;
    }
    GLuint buffers[2] = {0, 0};
    glGenBuffers(2, buffers);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(Vertex)),
                 vertices_.data(), GL_STREAM_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
    static_assert(sizeof(Face) == 3 * sizeof(int));
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.faces.size() * sizeof(Face)),
                 mesh.faces.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, color)));
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(mesh.faces.size() * 3), GL_UNSIGNED_INT, nullptr);
    glDeleteBuffers(2, buffers);
  }
  glBindVertexArray(0);
  glDeleteVertexArrays(1, &vao);
}

}  // namespace orthoset
