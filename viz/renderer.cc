#include "viz/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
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

bool same_color(const Color& a, const Color& b) { return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a; }

bool same_instance(const MeshInstance& a, const MeshInstance& b) {
  return a.mesh == b.mesh && a.X_WM.matrix() == b.X_WM.matrix() && same_color(a.color, b.color);
}

/// Render pixels [x0, x1) × [y0, y1), rows counted from the top of the image (the framebuffer is
/// drawn upside down, so these are also GL's window rows).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  long area() const { return empty() ? 0 : long(x1 - x0) * (y1 - y0); }
  bool intersects(const PixelRect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  PixelRect united(const PixelRect& o) const {
    if (empty()) return o;
    if (o.empty()) return *this;
    return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
  }
};

// Polylines are culled against the redrawn rectangles in runs of this many segments.
constexpr std::size_t kSegmentsPerChunk = 32;

// Rasterisation touches only pixels whose centres lie inside a primitive: two render pixels beyond a
// primitive's projected bounds (for lines: their quads, see chunk_bounds) is a safe bound for what it
// can change.
constexpr int kRectMarginPx = 2;

// Every redraw pass costs about as much as rasterising this many render pixels (measured on llvmpipe:
// ~0.2 ms a pass against ~3 ns a pixel); two rectangles are redrawn as one when their union wastes less.
constexpr long kPassCostPx = 64 * 1024;

// Beyond this fraction of the picture, one full redraw is cheaper than several partial ones.
constexpr double kFullRedrawShare = 0.5;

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
    Eigen::Vector3f lower = Eigen::Vector3f::Zero(), upper = Eigen::Vector3f::Zero();  // bounding box (mesh frame)
  };
  std::map<const TriangleMesh*, GpuMesh> meshes;

  // What the previous render() drew and where, so that the next one redraws only the pixels that can
  // differ. The framebuffer keeps the previous picture; `picture` holds it reduced to the output size.
  struct Drawn {
    bool valid = false;
    Eigen::Matrix4f view_projection = Eigen::Matrix4f::Zero();
    Color background;
    std::vector<MeshInstance> meshes;
    std::vector<PixelRect> mesh_rects;
    std::vector<Polyline> polylines;
    std::vector<std::vector<PixelRect>> chunk_rects;  // per polyline, per run of kSegmentsPerChunk segments
  } drawn;
  cv::Mat picture;                     // BGRA, output size: the drawn scene reduced, without the overlay
  cv::Mat overlaid;                    // BGR, output size: the picture with the overlay (kept to reuse its memory)
  std::vector<std::uint8_t> readback;  // BGRA rows of one redrawn rectangle at the render size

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
    picture.create(height, width, CV_8UC4);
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
    if (!mesh->positions.empty()) {
      gpu.lower = gpu.upper = mesh->positions.front();
      for (const Eigen::Vector3f& p : mesh->positions) {
        gpu.lower = gpu.lower.cwiseMin(p);
        gpu.upper = gpu.upper.cwiseMax(p);
      }
    }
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

  // Where a world point lands in render pixels, or nothing when it is behind the camera.
  static bool to_render_pixels(const Eigen::Matrix4f& view_projection, const Eigen::Vector3f& p_W, int w, int h,
                               Eigen::Vector2f& pixel) {
    const Eigen::Vector4f clip = view_projection * p_W.homogeneous();
    if (clip.w() <= 1e-6f) return false;
    pixel = Eigen::Vector2f((clip.x() / clip.w() + 1) * 0.5f * w, (clip.y() / clip.w() + 1) * 0.5f * h);
    return true;
  }

  PixelRect whole() const { return {0, 0, render_width, render_height}; }

  // The rectangle of render pixels that can hold the points, grown by `margin_px`, within the picture;
  // the whole picture when a point is behind the camera.
  PixelRect bounds(const Eigen::Matrix4f& view_projection, const std::vector<Eigen::Vector3f>& points_W,
                   double margin_px) const {
    Eigen::Vector2f lower(1e30f, 1e30f), upper(-1e30f, -1e30f), pixel;
    for (const Eigen::Vector3f& p : points_W) {
      if (!to_render_pixels(view_projection, p, render_width, render_height, pixel)) return whole();
      lower = lower.cwiseMin(pixel);
      upper = upper.cwiseMax(pixel);
    }
    const float margin = static_cast<float>(margin_px) + kRectMarginPx;
    PixelRect rect{static_cast<int>(std::floor(lower.x() - margin)), static_cast<int>(std::floor(lower.y() - margin)),
                   static_cast<int>(std::ceil(upper.x() + margin)), static_cast<int>(std::ceil(upper.y() + margin))};
    rect.x0 = std::clamp(rect.x0, 0, render_width);
    rect.x1 = std::clamp(rect.x1, 0, render_width);
    rect.y0 = std::clamp(rect.y0, 0, render_height);
    rect.y1 = std::clamp(rect.y1, 0, render_height);
    return rect;
  }

  PixelRect mesh_bounds(const MeshInstance& instance, const Eigen::Matrix4f& view_projection) {
    const GpuMesh& gpu = upload(instance.mesh);
    const Eigen::Matrix4f X_WM = instance.X_WM.matrix().cast<float>();
    std::vector<Eigen::Vector3f> corners;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3f corner((c & 1) ? gpu.upper.x() : gpu.lower.x(), (c & 2) ? gpu.upper.y() : gpu.lower.y(),
                                   (c & 4) ? gpu.upper.z() : gpu.lower.z());
      corners.push_back((X_WM * corner.homogeneous()).head<3>());
    }
    return bounds(view_projection, corners, 0);
  }

  // Chunk c of a polyline covers its points [c·kSegmentsPerChunk, (c+1)·kSegmentsPerChunk] (segments
  // share their end points, so consecutive chunks share one point).
  static std::size_t chunk_count(const Polyline& line) {
    return line.points_W.size() < 2 ? 0 : (line.points_W.size() - 2) / kSegmentsPerChunk + 1;
  }

  std::vector<PixelRect> chunk_bounds(const Polyline& line, const Eigen::Matrix4f& view_projection) const {
    std::vector<PixelRect> rects;
    std::vector<Eigen::Vector3f> points;
    for (std::size_t c = 0; c < chunk_count(line); ++c) {
      points.clear();
      const std::size_t last = std::min((c + 1) * kSegmentsPerChunk, line.points_W.size() - 1);
      for (std::size_t k = c * kSegmentsPerChunk; k <= last; ++k) points.push_back(line.points_W[k].cast<float>());
      // A segment's quad reaches half the width along and across it from each end: at most
      // width·√2/2 from the end point in x or y.
      rects.push_back(bounds(view_projection, points, std::sqrt(0.5) * line.width_px * supersample));
    }
    return rects;
  }

  // The rectangles whose pixels may differ from the previous render: the old and new place of every
  // mesh that changed, and of every run of polyline segments that is new or gone.
  std::vector<PixelRect> changed_rects(const DrawScene& scene, const Drawn& now) const {
    std::vector<PixelRect> changed;
    const std::size_t mesh_count = std::max(drawn.meshes.size(), now.meshes.size());
    for (std::size_t i = 0; i < mesh_count; ++i) {
      const bool in_old = i < drawn.meshes.size(), in_new = i < now.meshes.size();
      if (in_old && in_new && same_instance(drawn.meshes[i], now.meshes[i])) continue;
      if (in_old) changed.push_back(drawn.mesh_rects[i]);
      if (in_new) changed.push_back(now.mesh_rects[i]);
    }
    const std::size_t line_count = std::max(drawn.polylines.size(), scene.polylines.size());
    for (std::size_t l = 0; l < line_count; ++l) {
      const bool in_old = l < drawn.polylines.size(), in_new = l < scene.polylines.size();
      // Points shared by both versions: chunks made only of them are drawn identically.
      std::size_t common = 0;
      if (in_old && in_new) {
        const Polyline& a = drawn.polylines[l];
        const Polyline& b = scene.polylines[l];
        if (same_color(a.color, b.color) && a.width_px == b.width_px) {
          while (common < a.points_W.size() && common < b.points_W.size() && a.points_W[common] == b.points_W[common]) ++common;
        }
      }
      auto add_changed_chunks = [&](const Polyline& line, const std::vector<PixelRect>& rects) {
        for (std::size_t c = 0; c < rects.size(); ++c) {
          const std::size_t last = std::min((c + 1) * kSegmentsPerChunk, line.points_W.size() - 1);
          if (last >= common) changed.push_back(rects[c]);
        }
      };
      if (in_old) add_changed_chunks(drawn.polylines[l], drawn.chunk_rects[l]);
      if (in_new) add_changed_chunks(scene.polylines[l], now.chunk_rects[l]);
    }
    return changed;
  }

  // Rectangles grown to whole supersampling blocks (so that each reduces on its own), then merged
  // while one pass over the union costs less than two passes.
  std::vector<PixelRect> redraw_passes(std::vector<PixelRect> rects) const {
    std::vector<PixelRect> passes;
    for (PixelRect r : rects) {
      if (r.empty()) continue;
      r.x0 -= r.x0 % supersample;
      r.y0 -= r.y0 % supersample;
      r.x1 = std::min(render_width, (r.x1 + supersample - 1) / supersample * supersample);
      r.y1 = std::min(render_height, (r.y1 + supersample - 1) / supersample * supersample);
      passes.push_back(r);
    }
    for (bool merged = true; merged;) {
      merged = false;
      for (std::size_t i = 0; i < passes.size() && !merged; ++i) {
        for (std::size_t j = i + 1; j < passes.size() && !merged; ++j) {
          const PixelRect both = passes[i].united(passes[j]);
          if (passes[i].intersects(passes[j]) || both.area() <= passes[i].area() + passes[j].area() + kPassCostPx) {
            passes[i] = both;
            passes.erase(passes.begin() + static_cast<std::ptrdiff_t>(j));
            merged = true;
          }
        }
      }
    }
    long area = 0;
    for (const PixelRect& p : passes) area += p.area();
    if (area > kFullRedrawShare * whole().area()) return {whole()};
    return passes;
  }

  void upload_polylines(const std::vector<Polyline>& polylines) {
    std::vector<float> points;
    for (const Polyline& line : polylines) {
      for (const geometry::Vec3& p : line.points_W) {
        points.insert(points.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      }
    }
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(points.size() * sizeof(float)), points.data(), GL_STREAM_DRAW);
  }

  // The polylines' chunks that touch `pass`, consecutive ones in one draw call.
  void draw_polylines(const std::vector<Polyline>& polylines, const std::vector<std::vector<PixelRect>>& chunk_rects,
                      const Eigen::Matrix4f& view_projection, const PixelRect& pass) {
    glUseProgram(line_program);
    glUniformMatrix4fv(glGetUniformLocation(line_program, "view_projection"), 1, GL_FALSE, view_projection.data());
    glUniform2f(glGetUniformLocation(line_program, "viewport_px"), static_cast<float>(render_width),
                static_cast<float>(render_height));
    glBindVertexArray(line_vao);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    // Lines are tested against the meshes' depth but write none, so that a later polyline always
    // shows over an earlier one at the same place (an agent's path over the object it carries).
    glDepthMask(GL_FALSE);
    GLint first = 0;
    for (std::size_t l = 0; l < polylines.size(); ++l) {
      const Polyline& line = polylines[l];
      glUniform1f(glGetUniformLocation(line_program, "width_px"), static_cast<float>(line.width_px * supersample));
      glUniform4f(glGetUniformLocation(line_program, "color"), static_cast<float>(line.color.r),
                  static_cast<float>(line.color.g), static_cast<float>(line.color.b),
                  static_cast<float>(line.color.a));
      const std::size_t chunks = chunk_rects[l].size();
      for (std::size_t c = 0; c < chunks;) {
        if (!chunk_rects[l][c].intersects(pass)) {
          ++c;
          continue;
        }
        const std::size_t begin = c;
        while (c < chunks && chunk_rects[l][c].intersects(pass)) ++c;
        const std::size_t first_point = begin * kSegmentsPerChunk;
        const std::size_t last_point = std::min(c * kSegmentsPerChunk, line.points_W.size() - 1);
        glDrawArrays(GL_LINE_STRIP, first + static_cast<GLint>(first_point), static_cast<GLsizei>(last_point - first_point + 1));
      }
      first += static_cast<GLint>(line.points_W.size());
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glBindVertexArray(0);
  }

  // Everything that touches `pass`, drawn in the same order as for the whole picture, so that every
  // pixel inside it gets exactly the value a full redraw would give it.
  void draw_pass(const DrawScene& scene, const Drawn& now, const std::vector<std::size_t>& translucent,
                 const Eigen::Matrix4f& view_projection, const PixelRect& pass) {
    glScissor(pass.x0, pass.y0, pass.x1 - pass.x0, pass.y1 - pass.y0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glUseProgram(mesh_program);
    for (std::size_t i = 0; i < now.meshes.size(); ++i) {
      if (!is_translucent(now.meshes[i].color) && now.mesh_rects[i].intersects(pass)) draw_mesh(now.meshes[i]);
    }
    draw_polylines(scene.polylines, now.chunk_rects, view_projection, pass);
    // Translucent meshes last, far to near, without writing depth, front faces only: each shows one
    // layer blended over what lies behind it.
    glUseProgram(mesh_program);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    for (std::size_t i : translucent) {
      if (now.mesh_rects[i].intersects(pass)) draw_mesh(now.meshes[i]);
    }
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  // Reads the pass back and reduces it by area averaging into its place in `picture`: blocks of
  // supersample × supersample pixels never straddle two passes, so the result equals reducing the
  // whole framebuffer. BGRA is llvmpipe's own layout, so the read-back is a plain copy.
  void reduce_into_picture(const PixelRect& pass) {
    const int w = pass.x1 - pass.x0, h = pass.y1 - pass.y0;
    readback.resize(static_cast<std::size_t>(w) * h * 4);
    glReadPixels(pass.x0, pass.y0, w, h, GL_BGRA, GL_UNSIGNED_BYTE, readback.data());
    const cv::Mat rendered(h, w, CV_8UC4, readback.data());
    cv::Mat target = picture(cv::Rect(pass.x0 / supersample, pass.y0 / supersample, w / supersample, h / supersample));
    if (supersample > 1) cv::resize(rendered, target, target.size(), 0, 0, cv::INTER_AREA);
    else rendered.copyTo(target);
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
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_SCISSOR_TEST);

  const double aspect = static_cast<double>(gl.width) / gl.height;
  // Drawn upside down (clip y negated, so the winding flips too): GL's first row read back is then
  // the image's top row, and no flip of the read-back pixels is needed.
  const Eigen::Matrix4d flip_y = Eigen::Vector4d(1, -1, 1, 1).asDiagonal();
  const Eigen::Matrix4f view_projection = to_float(flip_y * camera.projection_matrix(aspect) * camera.view_matrix());
  glFrontFace(GL_CW);
  const Eigen::Vector3f to_light_W = camera.light_direction().cast<float>();

  Impl::Drawn now;
  now.valid = true;
  now.view_projection = view_projection;
  now.background = scene.background;
  now.meshes = scene.meshes;
  for (const MeshInstance& instance : scene.meshes) {
    FERRY_CHECK(instance.mesh != nullptr);
    now.mesh_rects.push_back(gl.mesh_bounds(instance, view_projection));
  }
  for (const Polyline& line : scene.polylines) now.chunk_rects.push_back(gl.chunk_bounds(line, view_projection));

  // Only what changed since the previous picture of the same view is drawn again.
  const bool same_view = gl.drawn.valid && gl.drawn.view_projection == view_projection &&
                         same_color(gl.drawn.background, scene.background);
  const std::vector<PixelRect> passes = same_view ? gl.redraw_passes(gl.changed_rects(scene, now))
                                                  : std::vector<PixelRect>{gl.whole()};

  if (!passes.empty()) {
    glUseProgram(gl.mesh_program);
    glUniformMatrix4fv(glGetUniformLocation(gl.mesh_program, "view_projection"), 1, GL_FALSE, view_projection.data());
    glUniform3fv(glGetUniformLocation(gl.mesh_program, "to_light_W"), 1, to_light_W.data());
    glUniform1f(glGetUniformLocation(gl.mesh_program, "ambient"), static_cast<float>(kAmbient));
    std::vector<std::size_t> translucent;
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
      if (is_translucent(scene.meshes[i].color)) translucent.push_back(i);
    }
    const Eigen::Matrix4d view = camera.view_matrix();
    auto depth = [&](std::size_t i) { return -(view * scene.meshes[i].X_WM.translation().homogeneous()).z(); };
    std::stable_sort(translucent.begin(), translucent.end(), [&](std::size_t a, std::size_t b) { return depth(a) > depth(b); });
    gl.upload_polylines(scene.polylines);
    for (const PixelRect& pass : passes) gl.draw_pass(scene, now, translucent, view_projection, pass);
    for (const PixelRect& pass : passes) gl.reduce_into_picture(pass);
  }
  glDisable(GL_SCISSOR_TEST);
  now.polylines = scene.polylines;
  gl.drawn = std::move(now);

  cv::cvtColor(gl.picture, gl.overlaid, cv::COLOR_BGRA2BGR);
  // OpenCV puts pixel centres at integer coordinates, project() at half-integers.
  internal::draw_overlay(gl.overlaid, scene, [&](const geometry::Vec3& p_W) {
    const Eigen::Vector3d p = project(camera, p_W);
    return Eigen::Vector3d(p.x() - 0.5, p.y() - 0.5, p.z());
  });
  return internal::from_bgr(gl.overlaid);
}

}  // namespace ferry::viz
