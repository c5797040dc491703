#pragma once

// Numbers as the program's tables, pages and CSV files show them.

#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace humsynth::app {

/// Degrees per radian: the files hold radians, people read degrees.
inline constexpr double kDeg = 180.0 / M_PI;

/// `value` with `decimals` places; `missing` where it is NaN or infinite (an unknown: a dash on a
/// page, an empty CSV cell).
inline std::string Fixed(double value, int decimals, std::string_view missing = "–") {
  if (!std::isfinite(value)) return std::string(missing);
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

}  // namespace humsynth::app
