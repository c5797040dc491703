#pragma once

/// Axis ticks a person reads at a glance: steps of 1, 2 or 5 times a power of ten.

#include <string>
#include <vector>

namespace humsynth::report {

/// Evenly spaced tick values, ascending; the first and last are the axis ends.
struct Ticks {
  std::vector<double> values;
  double step = 0.0;
  /// step = mantissa · 10^exponent with mantissa 1, 2 or 5: how many decimals a label needs.
  int exponent = 0;
};

/// Ticks whose ends enclose [lo, hi] (to a billionth of a step, so a range that starts or ends on
/// a tick doesn't grow a needless interval from rounding), with the largest nice step that gives
/// at least `max_intervals` / 2.5 intervals and at most `max_intervals` + 2. A range narrower than
/// double precision can split (including lo == hi) is widened to ±5 % around its middle, or ±0.5
/// around zero. Throws std::invalid_argument unless lo and hi are finite, lo <= hi and
/// max_intervals >= 1.
Ticks NiceTicks(double lo, double hi, int max_intervals = 5);

/// The label of tick `value`: as many decimals as the step needs and no more ("0.25" for a 0.05
/// step, "-10" for a step of 5), no "-0", '.' whatever the locale; scientific notation when the
/// step is below 1e-6 or the ticks reach 1e9.
std::string FormatTick(double value, const Ticks& ticks);

}  // namespace humsynth::report
