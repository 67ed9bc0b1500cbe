#include "viz/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <map>
#include <numeric>

#include "common/errors.h"
#include "viz/internal/cv_image.h"
#include "viz/internal/egl_context.h"
#include "viz/internal/overlay.h"

namespace ferry::viz {
namespace {

// GLSL 3.30 core: a Lambert + ambient two-sided headlight for meshes (see renderer.h).
constexpr const char* kMeshVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position_M;
layout(location = 1) in vec3 normal_M;
uniform mat4 X_WM;
uniform mat3 normal_matrix;
uniform mat4 view_projection;
out vec3 normal_W;
void main() {
  normal_W = normal_matrix * normal_M;
  gl_Position = view_projection * X_WM * vec4(position_M, 1.0);
}
)";

constexpr const char* kMeshFragmentShader = R"(#version 330 core
in vec3 normal_W;
uniform vec4 color;
uniform vec3 to_light_W;
uniform float ambient;
out vec4 fragment;
void main() {
  float n = length(normal_W);
  float lambert = n > 0.0 ? abs(dot(normal_W / n, to_light_W)) : 1.0;
  fragment = vec4(color.rgb * (ambient + (1.0 - ambient) * lambert), color.a);
}
)";

constexpr const char* kLineVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position_W;
uniform mat4 view_projection;
void main() { gl_Position = view_projection * vec4(position_W, 1.0); }
)";

// Core profiles only guarantee 1-pixel lines, so each segment becomes a screen-space quad of the
// wanted width, lengthened by half the width at both ends so that consecutive segments join.
constexpr const char* kLineGeometryShader = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 viewport_px;
uniform float width_px;
void emit(vec4 clip, vec2 offset_ndc) {
  gl_Position = vec4(clip.xy + offset_ndc * clip.w, clip.z, clip.w);
  EmitVertex();
}
void main() {
  vec4 a = gl_in[0].gl_Position;
  vec4 b = gl_in[1].gl_Position;
  if (a.w <= 0.0 || b.w <= 0.0) return;
  vec2 half_viewport = 0.5 * viewport_px;
  vec2 direction = (b.xy / b.w - a.xy / a.w) * half_viewport;
  float length_px = length(direction);
  direction = length_px > 1e-6 ? direction / length_px : vec2(1.0, 0.0);
  vec2 normal = vec2(-direction.y, direction.x);
  vec2 along = direction * (0.5 * width_px) / half_viewport;
  vec2 across = normal * (0.5 * width_px) / half_viewport;
  emit(a, -along - across);
  emit(a, -along + across);
  emit(b, along - across);
  emit(b, along + across);
  EndPrimitive();
}
)";

constexpr const char* kLineFragmentShader = R"(#version 330 core
uniform vec4 color;
out vec4 fragment;
void main() { fragment = color; }
)";

GLuint compile(GLenum stage, const char* source) {
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw RenderUnavailable(std::string("OpenGL shader compilation failed: ") + log);
  }
  return shader;
}

GLuint link_program(std::initializer_list<std::pair<GLenum, const char*>> stages) {
  const GLuint program = glCreateProgram();
  std::vector<GLuint> shaders;
  for (const auto& [stage, source] : stages) {
    shaders.push_back(compile(stage, source));
    glAttachShader(program, shaders.back());
  }
  glLinkProgram(program);
  for (GLuint shader : shaders) glDeleteShader(shader);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    throw RenderUnavailable(std::string("OpenGL program link failed: ") + log);
  }
  return program;
}

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) { return m.cast<float>(); }

bool is_translucent(const Color& color) { return color.a < 1.0; }

}  // namespace

struct Renderer::Impl {
  internal::EglContext context;
  int width = 0, height = 0, supersample = 1;
  int render_width = 0, render_height = 0;
  GLuint framebuffer = 0, color_buffer = 0, depth_buffer = 0;
  GLuint mesh_program = 0, line_program = 0;
  GLuint line_vao = 0, line_vbo = 0;

  struct GpuMesh {
    MeshPtr mesh;  // held so that the address used as key cannot be reused by another mesh
    GLuint vao = 0, vertex_buffer = 0, index_buffer = 0;
    GLsizei index_count = 0;
  };
  std::map<const TriangleMesh*, GpuMesh> meshes;
  std::vector<std::uint8_t> readback;

  Impl(int w, int h, int s) : width(w), height(h), supersample(s), render_width(w * s), render_height(h * s) {
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glGenRenderbuffers(1, &color_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, color_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, render_width, render_height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_buffer);
    glGenRenderbuffers(1, &depth_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, render_width, render_height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_buffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderUnavailable("OpenGL framebuffer of " + std::to_string(render_width) + "x" +
                              std::to_string(render_height) + " pixels is incomplete");
    }
    mesh_program = link_program({{GL_VERTEX_SHADER, kMeshVertexShader}, {GL_FRAGMENT_SHADER, kMeshFragmentShader}});
    line_program = link_program({{GL_VERTEX_SHADER, kLineVertexShader},
                                 {GL_GEOMETRY_SHADER, kLineGeometryShader},
                                 {GL_FRAGMENT_SHADER, kLineFragmentShader}});
    glGenVertexArrays(1, &line_vao);
    glGenBuffers(1, &line_vbo);
    glBindVertexArray(line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glBindVertexArray(0);
    readback.resize(static_cast<std::size_t>(render_width) * render_height * 4);
  }

  ~Impl() {
    context.make_current();
    for (auto& [key, gpu] : meshes) {
      glDeleteVertexArrays(1, &gpu.vao);
      glDeleteBuffers(1, &gpu.vertex_buffer);
      glDeleteBuffers(1, &gpu.index_buffer);
    }
    glDeleteVertexArrays(1, &line_vao);
    glDeleteBuffers(1, &line_vbo);
    glDeleteProgram(mesh_program);
    glDeleteProgram(line_program);
    glDeleteRenderbuffers(1, &color_buffer);
    glDeleteRenderbuffers(1, &depth_buffer);
    glDeleteFramebuffers(1, &framebuffer);
  }

  const GpuMesh& upload(const MeshPtr& mesh) {
    auto found = meshes.find(mesh.get());
    if (found != meshes.end()) return found->second;
    GpuMesh gpu;
    gpu.mesh = mesh;
    // Interleaved position and normal, 6 floats per vertex.
    std::vector<float> vertices;
    vertices.reserve(mesh->positions.size() * 6);
    for (std::size_t i = 0; i < mesh->positions.size(); ++i) {
      vertices.insert(vertices.end(), mesh->positions[i].data(), mesh->positions[i].data() + 3);
      vertices.insert(vertices.end(), mesh->normals[i].data(), mesh->normals[i].data() + 3);
    }
    glGenVertexArrays(1, &gpu.vao);
    glBindVertexArray(gpu.vao);
    glGenBuffers(1, &gpu.vertex_buffer);
    glBindBuffer(GL_ARRAY_BUFFER, gpu.vertex_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glGenBuffers(1, &gpu.index_buffer);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.index_buffer);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh->indices.size() * sizeof(std::uint32_t)),
                 mesh->indices.data(), GL_STATIC_DRAW);
    gpu.index_count = static_cast<GLsizei>(mesh->indices.size());
    glBindVertexArray(0);
    return meshes.emplace(mesh.get(), gpu).first->second;
  }

  void draw_mesh(const MeshInstance& instance) {
    const GpuMesh& gpu = upload(instance.mesh);
    const Eigen::Matrix4f X_WM = instance.X_WM.matrix().cast<float>();
    // Normals transform by the inverse transpose of the linear part (scaled spheres stay smooth).
    const Eigen::Matrix3f normal_matrix = instance.X_WM.linear().inverse().transpose().cast<float>();
    glUniformMatrix4fv(glGetUniformLocation(mesh_program, "X_WM"), 1, GL_FALSE, X_WM.data());
    glUniformMatrix3fv(glGetUniformLocation(mesh_program, "normal_matrix"), 1, GL_FALSE, normal_matrix.data());
    glUniform4f(glGetUniformLocation(mesh_program, "color"), static_cast<float>(instance.color.r),
                static_cast<float>(instance.color.g), static_cast<float>(instance.color.b),
                static_cast<float>(instance.color.a));
    glBindVertexArray(gpu.vao);
    glDrawElements(GL_TRIANGLES, gpu.index_count, GL_UNSIGNED_INT, nullptr);
  }

  void draw_polylines(const std::vector<Polyline>& polylines, const Eigen::Matrix4f& view_projection) {
    std::vector<float> points;
    for (const Polyline& line : polylines) {
      for (const geometry::Vec3& p : line.points_W) {
        points.insert(points.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      }
    }
    if (points.empty()) return;
    glUseProgram(line_program);
    glUniformMatrix4fv(glGetUniformLocation(line_program, "view_projection"), 1, GL_FALSE, view_projection.data());
    glUniform2f(glGetUniformLocation(line_program, "viewport_px"), static_cast<float>(render_width),
                static_cast<float>(render_height));
    glBindVertexArray(line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(points.size() * sizeof(float)), points.data(),
                 GL_STREAM_DRAW);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    // Lines are tested against the meshes' depth but write none, so that a later polyline always
    // shows over an earlier one at the same place (an agent's path over the object it carries).
    glDepthMask(GL_FALSE);
    GLint first = 0;
    for (const Polyline& line : polylines) {
      const auto count = static_cast<GLsizei>(line.points_W.size());
      glUniform1f(glGetUniformLocation(line_program, "width_px"), static_cast<float>(line.width_px * supersample));
      glUniform4f(glGetUniformLocation(line_program, "color"), static_cast<float>(line.color.r),
                  static_cast<float>(line.color.g), static_cast<float>(line.color.b),
                  static_cast<float>(line.color.a));
      if (count >= 2) glDrawArrays(GL_LINE_STRIP, first, count);
      first += count;
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glBindVertexArray(0);
  }
};

Renderer::Renderer(int width, int height, int supersample) {
  require_input(width >= 16 && width <= 8192 && height >= 16 && height <= 8192,
                "image size must be within 16…8192 pixels per side (got " + std::to_string(width) + "x" +
                    std::to_string(height) + ")");
  require_input(supersample >= 1 && supersample <= 4,
                "supersampling factor must be 1…4 (got " + std::to_string(supersample) + ")");
  impl_ = std::make_unique<Impl>(width, height, supersample);
}

Renderer::~Renderer() = default;

int Renderer::width() const { return impl_->width; }
int Renderer::height() const { return impl_->height; }
std::string Renderer::gl_renderer() const {
  impl_->context.make_current();
  return impl_->context.renderer_name();
}

Eigen::Vector3d Renderer::project(const Camera& camera, const geometry::Vec3& p_W) const {
  return camera.project(p_W, impl_->width, impl_->height);
}

Image Renderer::render(const DrawScene& scene, const Camera& camera) {
  Impl& gl = *impl_;
  gl.context.make_current();
  glBindFramebuffer(GL_FRAMEBUFFER, gl.framebuffer);
  glViewport(0, 0, gl.render_width, gl.render_height);
  glClearColor(static_cast<float>(scene.background.r), static_cast<float>(scene.background.g),
               static_cast<float>(scene.background.b), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);

  const double aspect = static_cast<double>(gl.width) / gl.height;
  // Drawn upside down (clip y negated, so the winding flips too): GL's first row read back is then
  // the image's top row, and no flip of the read-back pixels is needed.
  const Eigen::Matrix4d flip_y = Eigen::Vector4d(1, -1, 1, 1).asDiagonal();
  const Eigen::Matrix4f view_projection = to_float(flip_y * camera.projection_matrix(aspect) * camera.view_matrix());
  glFrontFace(GL_CW);
  const Eigen::Vector3f to_light_W = camera.light_direction().cast<float>();

  glUseProgram(gl.mesh_program);
  glUniformMatrix4fv(glGetUniformLocation(gl.mesh_program, "view_projection"), 1, GL_FALSE, view_projection.data());
  glUniform3fv(glGetUniformLocation(gl.mesh_program, "to_light_W"), 1, to_light_W.data());
  glUniform1f(glGetUniformLocation(gl.mesh_program, "ambient"), static_cast<float>(kAmbient));
  std::vector<const MeshInstance*> translucent;
  for (const MeshInstance& instance : scene.meshes) {
    FERRY_CHECK(instance.mesh != nullptr);
    if (is_translucent(instance.color)) translucent.push_back(&instance);
    else gl.draw_mesh(instance);
  }

  gl.draw_polylines(scene.polylines, view_projection);

  // Translucent meshes last, far to near, without writing depth, front faces only: each shows one
  // layer blended over what lies behind it.
  if (!translucent.empty()) {
    const Eigen::Matrix4d view = camera.view_matrix();
    auto depth = [&](const MeshInstance* m) { return -(view * m->X_WM.translation().homogeneous()).z(); };
    std::stable_sort(translucent.begin(), translucent.end(),
                     [&](const MeshInstance* a, const MeshInstance* b) { return depth(a) > depth(b); });
    glUseProgram(gl.mesh_program);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    for (const MeshInstance* instance : translucent) gl.draw_mesh(*instance);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  // BGRA is llvmpipe's own pixel layout, so the read-back is a plain copy; the alpha channel is
  // dropped after the reduction, on 1/supersample² of the pixels.
  glReadPixels(0, 0, gl.render_width, gl.render_height, GL_BGRA, GL_UNSIGNED_BYTE, gl.readback.data());
  const cv::Mat rendered(gl.render_height, gl.render_width, CV_8UC4, gl.readback.data());
  cv::Mat reduced;
  if (gl.supersample > 1) cv::resize(rendered, reduced, cv::Size(gl.width, gl.height), 0, 0, cv::INTER_AREA);
  else reduced = rendered;
  cv::Mat bgr;
  cv::cvtColor(reduced, bgr, cv::COLOR_BGRA2BGR);

  // OpenCV puts pixel centres at integer coordinates, project() at half-integers.
  internal::draw_overlay(bgr, scene, [&](const geometry::Vec3& p_W) {
    const Eigen::Vector3d p = project(camera, p_W);
    return Eigen::Vector3d(p.x() - 0.5, p.y() - 0.5, p.z());
  });
  return internal::from_bgr(bgr);
}

}  // namespace ferry::viz
