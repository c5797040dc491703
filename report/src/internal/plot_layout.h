#pragma once

// What the line plot and the bar chart draw alike: the frame of a plot (title, value axis with
// grid, legend) and the arithmetic of placing it.

#include <humsynth/report/nice_ticks.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "internal/svg_writer.h"

namespace humsynth::report::internal {

constexpr double kFontSize = 12.0;
constexpr double kTitleFontSize = 14.0;
constexpr double kTickLength = 5.0;
/// The smallest width and height (px) a plot's frame and labels fit in.
constexpr int kMinWidth = 160;
constexpr int kMinHeight = 120;

/// Colour `index` of Okabe and Ito's palette (wrapping round), chosen because its colours stay
/// distinct with the common colour-vision deficiencies; its yellow, weak on white, comes last.
std::string_view PaletteColour(std::size_t index);

/// "label (unit)", or whichever of the two is given.
std::string AxisTitle(std::string_view label, std::string_view unit);

/// Linear map from values [v0, v1] to pixels [p0, p1] (for y, p0 is the bottom).
struct Scale {
  double v0, v1, p0, p1;
  double operator()(double v) const { return p0 + (v - v0) / (v1 - v0) * (p1 - p0); }
};

/// The rectangle the data are drawn in, px from the top-left corner.
struct PlotArea {
  double left, top, right, bottom;
  double width() const { return right - left; }
  double height() const { return bottom - top; }
};

/// How many tick intervals `length` px holds at about `spacing` px each (at least 2).
int IntervalsFor(double length, double spacing);

/// Width of the widest label of `ticks`.
double TickLabelWidth(const Ticks& ticks);

/// The left margin a value axis with `ticks` and `title` needs, and the top margin for `title`.
double ValueAxisMargin(const Ticks& ticks, std::string_view axis_title);
double TitleMargin(std::string_view title);

void DrawTitle(SvgWriter& svg, double width, std::string_view title);

/// Along the left of `area`: grid lines across it at every tick, tick marks, labels (class
/// "y-tick-label") and the axis title turned upright.
void DrawValueAxis(SvgWriter& svg, const PlotArea& area, const Ticks& ticks, const Scale& y,
                   std::string_view title);

/// A line across `area` at pixel height `y` (the value axis' zero, or the plot's floor).
void DrawBaseline(SvgWriter& svg, const PlotArea& area, double y);

void DrawNoData(SvgWriter& svg, const PlotArea& area);

struct LegendEntry {
  std::string_view name;
  std::string_view colour;
};
enum class Swatch { kLine, kBox };

/// Width of a legend column holding `entries`.
double LegendWidth(const std::vector<LegendEntry>& entries);

/// A column of swatches and names (class "legend-label") from (x, y) downwards.
void DrawLegend(SvgWriter& svg, double x, double y, const std::vector<LegendEntry>& entries,
                Swatch swatch);

}  // namespace humsynth::report::internal
