#pragma once
// Headless OpenGL rendering of a DrawScene into an Image (EGL surfaceless context, Mesa llvmpipe on
// CPU-only machines). Anti-aliasing by supersampling: the scene is drawn at `supersample` times the
// output size and reduced by area averaging (on llvmpipe 4× MSAA at the output size plus its resolve
// blit cost as much as drawing at 2× and reducing on the CPU: docs/figures.md).
//
// Consecutive pictures of the same view redraw only what changed: render() compares the scene with
// the previous one (meshes by index: mesh, pose, colour; polylines by their common leading points)
// and draws everything again inside the rectangles where a changed primitive was or is, keeping the
// other pixels. The result is bit for bit that of drawing the whole scene (tests/viz/renderer_test.cc).
//
// Shading: Lambert with ambient, a directional light d = Camera::light_direction() (from the camera,
// tilted towards the sky), two-sided: intensity = ambient + (1 − ambient)·|n·d|. A top-down camera's
// light points straight down, so floors and the tops of spheres show their exact colour.
#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>

#include "viz/camera.h"
#include "viz/draw_scene.h"
#include "viz/image.h"

namespace ferry::viz {

/// EGL or OpenGL cannot start on this machine (no Mesa EGL, no surfaceless platform, no GL 3.3 core).
class RenderUnavailable : public std::runtime_error {
 public:
  explicit RenderUnavailable(const std::string& message) : std::runtime_error(message) {}
};

class Renderer {
 public:
  /// Ambient share of the light (dimensionless, in [0, 1]).
  static constexpr double kAmbient = 0.35;

  /// An offscreen renderer for images of `width` × `height` pixels. Throws RenderUnavailable when EGL
  /// cannot start, ferry::InputError for sizes outside 16…8192 or supersampling outside 1…4.
  Renderer(int width, int height, int supersample = 2);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const;
  int height() const;
  /// The GL_RENDERER string of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string gl_renderer() const;

  /// Draws the scene: opaque meshes, polylines, translucent meshes back to front, then (at the output
  /// resolution) markers, labels, the legend and the title. Only the parts that differ from the
  /// previous call's scene are rasterised again (see above); the overlay is always drawn afresh.
  Image render(const DrawScene& scene, const Camera& camera);

  /// camera.project(p_W, width(), height()).
  Eigen::Vector3d project(const Camera& camera, const geometry::Vec3& p_W) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ferry::viz
