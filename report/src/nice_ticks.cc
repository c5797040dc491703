#include <humsynth/report/nice_ticks.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace humsynth::report {
namespace {

// 10^n exactly for the |n| <= 22 a double holds exactly; tick values are built from it so that
// the 0.3 tick is the double nearest 0.3, not 3 × 0.1.
double PowerOfTen(int n) {
  double p = 1.0;
  for (int i = 0; i < std::abs(n); ++i) p *= 10.0;
  return p;
}

}  // namespace

Ticks NiceTicks(double lo, double hi, int max_intervals) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi || max_intervals < 1) {
    throw std::invalid_argument(
        "NiceTicks: expected finite lo <= hi and max_intervals >= 1, got [" + std::to_string(lo) +
        ", " + std::to_string(hi) + "] and " + std::to_string(max_intervals));
  }
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo <= magnitude * 1e-9) {
    const double middle = 0.5 * (lo + hi);
    const double half = magnitude > 0.0 ? 0.05 * magnitude : 0.5;
    lo = middle - half;
    hi = middle + half;
  }

  Ticks ticks;
  const double raw = (hi - lo) / max_intervals;
  ticks.exponent = static_cast<int>(std::floor(std::log10(raw)));
  // In [1, 10) up to rounding; one that rounding put just above 2 (or 1, or 5) still means that
  // step, not the next larger one.
  const double fraction = raw / std::pow(10.0, ticks.exponent) / (1.0 + 1e-9);
  int mantissa = 1;
  if (fraction <= 1.0) {
    mantissa = 1;
  } else if (fraction <= 2.0) {
    mantissa = 2;
  } else if (fraction <= 5.0) {
    mantissa = 5;
  } else {
    mantissa = 1;
    ++ticks.exponent;
  }
  // Keep the power of ten exact where a double can, and divide by it for negative exponents.
  const bool exact = std::abs(ticks.exponent) <= 22;
  const double power = exact ? PowerOfTen(ticks.exponent) : std::pow(10.0, ticks.exponent);
  const auto tick = [&](double k) {
    if (!exact) return k * mantissa * power;
    return ticks.exponent < 0 ? k * mantissa / power : k * mantissa * power;
  };
  ticks.step = tick(1.0);

  constexpr double kSlack = 1e-9;  // of a step: see the header
  double first = std::floor(lo / ticks.step + kSlack);
  double last = std::ceil(hi / ticks.step - kSlack);
  while (tick(first) > lo + kSlack * ticks.step) --first;
  while (tick(last) < hi - kSlack * ticks.step) ++last;
  for (double k = first; k <= last; ++k) ticks.values.push_back(tick(k));
  return ticks;
}

std::string FormatTick(double value, const Ticks& ticks) {
  // Rounding leaves -1e-17 where the tick is zero; it would print as "-0".
  if (std::abs(value) < 1e-6 * ticks.step) value = 0.0;
  double largest = 0.0;
  for (const double v : ticks.values) largest = std::max(largest, std::abs(v));

  char buffer[64];
  std::to_chars_result result;
  if (ticks.exponent < -6 || largest >= 1e9) {
    // Significant digits down to the step's own.
    const int leading =
        value == 0.0 ? ticks.exponent : static_cast<int>(std::floor(std::log10(std::abs(value))));
    const int precision = std::clamp(leading - ticks.exponent, 0, 16);
    result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::scientific,
                           precision);
  } else {
    result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed,
                           std::max(0, -ticks.exponent));
  }
  return std::string(buffer, result.ptr);
}

}  // namespace humsynth::report
