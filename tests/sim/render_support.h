#pragma once

// What the rendering tests share: a skip when no GL context can be had (or under the sanitizers),
// and a count of clearly red pixels.

#include <gtest/gtest.h>
#include <humsynth/sim/image.h>

#include <cstdlib>

// Mesa's llvmpipe, loaded by EGL, leaks about a hundred bytes from inside its DRI driver (which is
// unloaded at exit, so LeakSanitizer cannot even name the frames), and the asan preset runs with
// detect_leaks=1: the tests that draw run in the release build only. The ones that need no GL
// context (options, bad input, PNG, strips) run under the sanitizers too.
#if defined(__SANITIZE_ADDRESS__)
#define HUMSYNTH_SKIP_GL_UNDER_SANITIZERS()                                                    \
  GTEST_SKIP() << "draws with Mesa, whose DRI driver leaks at exit under LeakSanitizer; runs " \
                  "in the release build"
#else
#define HUMSYNTH_SKIP_GL_UNDER_SANITIZERS() static_cast<void>(0)
#endif

// `made` is a RendererOrError: skips the test, saying why, when there is no renderer.
#define HUMSYNTH_REQUIRE_RENDERER(made)                                               \
  do {                                                                                \
    if (!(made)) GTEST_SKIP() << "no offscreen GL on this machine: " << (made).error; \
  } while (false)

namespace humsynth::sim::testing {

/// A pixel a person would call red: a bright red channel well above green and blue.
inline bool IsRed(const std::uint8_t* p) {
  return p[0] > 110 && p[0] > 2 * p[1] && p[0] > 2 * p[2];
}

inline int CountRed(const Image& image) {
  int count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) count += IsRed(image.pixel(x, y)) ? 1 : 0;
  return count;
}

}  // namespace humsynth::sim::testing
