#pragma once
// A headless OpenGL 3.3+ core context on EGL's surfaceless platform (Mesa llvmpipe on machines with
// no display and no GPU, docs/dependencies.md "EGL headless on Mesa llvmpipe"). All drawing goes into framebuffer objects;
// the context owns no window surface.
#include <EGL/egl.h>

#include <string>

namespace ferry::viz::internal {

class EglContext {
 public:
  /// Creates and makes current a core-profile context. Throws viz::RenderUnavailable with the EGL
  /// step and error code when the platform, a pbuffer config or a core context is missing.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current on the calling thread (contexts are per thread in EGL).
  void make_current() const;
  /// The GL_RENDERER string, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer_name() const;

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace ferry::viz::internal
