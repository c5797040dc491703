#pragma once

/// Grouped bar charts (per-joint errors: one group of bars per joint, one bar per measure) as
/// self-contained SVG.

#include <humsynth/report/line_plot.h>

#include <string>
#include <vector>

namespace humsynth::report {

/// One bar in every category, e.g. the rms position error of every joint.
struct BarSeries {
  std::string name;            ///< legend text, e.g. "rms"
  std::vector<double> values;  ///< one per category; NaN or infinite: no bar (not measured)
  /// Empty, or one per category: an error bar from value − e to value + e (e.g. one σ of the
  /// estimate); NaN, infinite or zero: none.
  std::vector<double> errors;
  std::string colour;  ///< any SVG colour; empty takes the next of the palette
};

struct BarChart {
  std::string title;
  std::vector<std::string> categories;  ///< along the x axis, e.g. joint names
  AxisTitle y;
  std::vector<BarSeries> series;  ///< side by side within each category, in this order
  int width = 720;                ///< px
  int height = 320;
};

/// `chart` as one `<svg>` element, without XML declaration so HTML can inline it: a value axis
/// from nice ticks enclosing zero and every finite value ± error, one `<rect class="bar">` per
/// finite value (with category, series and value as tooltip), one `<path class="error-bar">` per
/// error bar, category labels (slanted when they would collide), a legend when there are several
/// series or any is named, and "no data" when nothing is finite. Throws std::invalid_argument
/// when a series' values (or non-empty errors) do not match the categories in number, or the size
/// is below 160 × 120.
std::string BarChartSvg(const BarChart& chart);

}  // namespace humsynth::report
