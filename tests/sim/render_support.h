#pragma once

// What the rendering tests share: a skip when no GL context can be had, and a count of clearly
// red pixels. The tests that draw run under the asan preset too: LeakSanitizer stays quiet because
// the EGL display is never terminated (egl_context.cc), so Mesa's allocations stay reachable.

#include <gtest/gtest.h>
#include <humsynth/sim/image.h>

#include <cstdlib>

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
