#pragma once

// An OpenGL context with no window and no surface: EGL on Mesa's surfaceless platform
// (EGL_MESA_platform_surfaceless), so rendering needs neither X nor a GPU. MuJoCo draws into its
// own framebuffer object, so the context never needs a surface of its own.

#include <memory>
#include <string>

namespace humsynth::sim::internal {

class EglContext {
 public:
  /// A new context, or null with `error` saying which step failed (no extension, no display,
  /// no config, no context) and EGL's error code.
  static std::unique_ptr<EglContext> Create(std::string& error);

  /// Makes the context current on the calling thread; throws std::runtime_error when EGL refuses.
  void MakeCurrent();
  /// Releases it from the calling thread (no-op when it is not current).
  void Release();

  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

 private:
  EglContext(void* display, void* context) : display_(display), context_(context) {}
  // EGLDisplay and EGLContext are opaque pointers; keeping EGL's header out of this one keeps
  // its macros out of the renderer's sources.
  void* display_;
  void* context_;
};

}  // namespace humsynth::sim::internal
