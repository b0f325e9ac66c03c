// The EGL back end of GlContext: a surfaceless EGL display (EGL_MESA_platform_surfaceless) with a
// core-profile 3.3 desktop OpenGL context and no surface at all, as the renderer draws into its
// own framebuffer objects. On a machine without a GPU, Mesa gives llvmpipe here as OSMesa does;
// GL calls go through glvnd's libOpenGL to whatever the context is.

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "render/gl.h"
#include "render/gl_context.h"

namespace gearsim::render {
namespace {

std::string EglError(const std::string& what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  return "EGL: " + what + " (error " + code + ")";
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    display_ = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, nullptr, nullptr)) {
      throw std::runtime_error(EglError(
          "no surfaceless display (Mesa's libegl-mesa0 provides EGL_MESA_platform_surfaceless)"));
    }
    try {
      if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error(EglError("no desktop OpenGL"));
      // No surface is ever made, but a configuration with none (the default asks for a window)
      // does not exist on this platform: pbuffer configurations are what it offers.
      const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE,
                                          EGL_PBUFFER_BIT, EGL_NONE};
      EGLConfig config = nullptr;
      EGLint configs = 0;
      if (!eglChooseConfig(display_, config_attributes, &config, 1, &configs) || configs < 1) {
        throw std::runtime_error(EglError("no OpenGL configuration"));
      }
      const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                           3,
                                           EGL_CONTEXT_MINOR_VERSION,
                                           3,
                                           EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                           EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                           EGL_NONE};
      context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
      if (context_ == EGL_NO_CONTEXT) {
        throw std::runtime_error(EglError("cannot create a core-profile 3.3 context"));
      }
      MakeCurrent();
    } catch (...) {
      Release();
      throw;
    }
  }
  ~EglContext() override { Release(); }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void MakeCurrent() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw std::runtime_error(EglError("cannot make the context current without a surface"));
    }
  }

  std::string Description() const override {
    return std::string("EGL surfaceless, ") +
           reinterpret_cast<const char*>(glGetString(GL_VERSION)) + ", " +
           reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  }

 private:
  void Release() {
    if (context_ != EGL_NO_CONTEXT) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
      context_ = EGL_NO_CONTEXT;
    }
    // The display stays initialized: it is one per process, shared by every context on it, and
    // eglTerminate is not counted, so terminating it here would break another renderer's context.
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> CreateOffscreenContext() { return std::make_unique<EglContext>(); }

}  // namespace gearsim::render
