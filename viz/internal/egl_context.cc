#include "viz/internal/egl_context.h"

#define GL_GLEXT_PROTOTYPES
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <sstream>

#include "viz/renderer.h"

namespace ferry::viz::internal {
namespace {

[[noreturn]] void fail(const std::string& step) {
  std::ostringstream message;
  message << "EGL headless rendering unavailable: " << step << " failed (EGL error 0x" << std::hex
          << eglGetError() << ")";
  throw RenderUnavailable(message.str());
}

// The surfaceless platform needs no X server, no GBM device and no environment variables. Its
// display is obtained through the EXT entry point, which exists on every EGL 1.4+ loader (glvnd).
EGLDisplay surfaceless_display() {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client_extensions == nullptr ||
      std::string(client_extensions).find("EGL_MESA_platform_surfaceless") == std::string::npos) {
    throw RenderUnavailable("EGL headless rendering unavailable: the EGL client lacks "
                            "EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 installed?)");
  }
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) fail("eglGetProcAddress(eglGetPlatformDisplayEXT)");
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) fail("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
  return display;
}

}  // namespace

EglContext::EglContext() {
  display_ = surfaceless_display();
  EGLint major = 0, minor = 0;
  if (eglInitialize(display_, &major, &minor) != EGL_TRUE) fail("eglInitialize");

  // A pbuffer-capable config: the default (window) surface type matches no config when surfaceless.
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                      EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (eglChooseConfig(display_, config_attributes, &config, 1, &num_configs) != EGL_TRUE || num_configs < 1) {
    fail("eglChooseConfig(EGL_PBUFFER_BIT, EGL_OPENGL_BIT)");
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    fail("eglBindAPI(EGL_OPENGL_API)");
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
  if (context_ == EGL_NO_CONTEXT) {
    fail("eglCreateContext(OpenGL 3.3 core)");
  }
  make_current();
}

EglContext::~EglContext() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  // eglTerminate is deliberately not called: the display is shared by every context of the process
  // (EGL returns the same handle), and terminating it would invalidate other live renderers.
}

void EglContext::make_current() const {
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    fail("eglMakeCurrent(surfaceless)");
  }
}

std::string EglContext::renderer_name() const {
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return name == nullptr ? std::string() : std::string(name);
}

}  // namespace ferry::viz::internal
