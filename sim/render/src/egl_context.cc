#include "internal/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace humsynth::sim::internal {
namespace {

std::string EglErrorText(const char* step) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(eglGetError()));
  return std::string(step) + " failed (EGL error " + code + ")";
}

// The surfaceless display, initialised once per process and never terminated: Mesa hands the
// same EGLDisplay to every caller, so one renderer's eglTerminate would pull it from under the
// others. (It also keeps LeakSanitizer quiet: a terminated display leaves blocks Mesa's unloaded
// driver allocated.) Null with `error` set when the platform is missing.
EGLDisplay SurfacelessDisplay(std::string& error) {
  static std::once_flag once;
  static EGLDisplay display = EGL_NO_DISPLAY;
  static std::string display_error;
  std::call_once(once, [] {
    const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!extensions || !std::strstr(extensions, "EGL_MESA_platform_surfaceless")) {
      display_error =
          "EGL has no surfaceless platform (EGL_MESA_platform_surfaceless); install Mesa's EGL "
          "(Debian: libegl-mesa0 libgl1-mesa-dri)";
      return;
    }
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) {
      display_error = "EGL lacks eglGetPlatformDisplayEXT";
      return;
    }
    EGLDisplay candidate = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (candidate == EGL_NO_DISPLAY) {
      display_error = EglErrorText("eglGetPlatformDisplayEXT(surfaceless)");
      return;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(candidate, &major, &minor)) {
      display_error = EglErrorText("eglInitialize");
      return;
    }
    display = candidate;
  });
  error = display_error;
  return display;
}

}  // namespace

std::unique_ptr<EglContext> EglContext::Create(std::string& error) {
  EGLDisplay display = SurfacelessDisplay(error);
  if (display == EGL_NO_DISPLAY) return nullptr;
  // MuJoCo 2.2.2 draws with legacy (compatibility-profile) OpenGL, not OpenGL ES.
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &count) || count < 1) {
    error = count < 1 ? "EGL has no RGBA8/depth24/stencil8 OpenGL config"
                      : EglErrorText("eglChooseConfig");
    return nullptr;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    error = EglErrorText("eglBindAPI(EGL_OPENGL_API)");
    return nullptr;
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    error = EglErrorText("eglCreateContext");
    return nullptr;
  }
  error.clear();
  return std::unique_ptr<EglContext>(new EglContext(display, context));
}

void EglContext::MakeCurrent() {
  if (eglGetCurrentContext() == context_) return;
  // No surface: MuJoCo renders into its own framebuffer (EGL_KHR_surfaceless_context).
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw std::runtime_error(EglErrorText("eglMakeCurrent"));
}

void EglContext::Release() {
  if (eglGetCurrentContext() == context_)
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

EglContext::~EglContext() {
  Release();
  eglDestroyContext(display_, context_);
}

}  // namespace humsynth::sim::internal
