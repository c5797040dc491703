#include "internal/plot_layout.h"

#include <algorithm>
#include <cmath>

namespace humsynth::report::internal {
namespace {

constexpr double kLegendRow = 18.0;
constexpr double kSwatch = 20.0;

}  // namespace

std::string_view PaletteColour(std::size_t index) {
  static constexpr std::string_view kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                  "#E69F00", "#56B4E9", "#000000", "#F0E442"};
  return kPalette[index % std::size(kPalette)];
}

std::string AxisTitle(std::string_view label, std::string_view unit) {
  if (unit.empty()) return std::string(label);
  if (label.empty()) return std::string(unit);
  return std::string(label) + " (" + std::string(unit) + ")";
}

int IntervalsFor(double length, double spacing) {
  return std::max(2, static_cast<int>(std::floor(length / spacing)));
}

double TickLabelWidth(const Ticks& ticks) {
  double widest = 0.0;
  for (const double v : ticks.values) {
    widest = std::max(widest, TextWidth(FormatTick(v, ticks), kFontSize));
  }
  return widest;
}

double ValueAxisMargin(const Ticks& ticks, std::string_view axis_title) {
  return 8.0 + (axis_title.empty() ? 0.0 : kFontSize + 8.0) + TickLabelWidth(ticks) + kTickLength +
         3.0;
}

double TitleMargin(std::string_view title) { return title.empty() ? 12.0 : kTitleFontSize + 20.0; }

void DrawTitle(SvgWriter& svg, double width, std::string_view title) {
  if (title.empty()) return;
  svg.WithText("text",
               {{"class", "title"},
                {"x", Px(width / 2)},
                {"y", Px(kTitleFontSize + 6.0)},
                {"text-anchor", "middle"},
                {"font-size", Px(kTitleFontSize)},
                {"font-weight", "bold"}},
               title);
}

void DrawValueAxis(SvgWriter& svg, const PlotArea& area, const Ticks& ticks, const Scale& y,
                   std::string_view title) {
  std::string grid, marks;
  for (const double v : ticks.values) {
    const std::string py = Px(y(v));
    grid += "M" + Px(area.left) + "," + py + "H" + Px(area.right);
    marks += "M" + Px(area.left - kTickLength) + "," + py + "H" + Px(area.left);
  }
  svg.Empty("path", {{"class", "grid"}, {"d", grid}, {"stroke", "#e0e0e0"}, {"fill", "none"}});
  svg.Empty("path", {{"class", "y-ticks"}, {"d", marks}, {"stroke", "#404040"}, {"fill", "none"}});
  svg.Empty("path", {{"class", "y-axis"},
                     {"d", "M" + Px(area.left) + "," + Px(area.top) + "V" + Px(area.bottom)},
                     {"stroke", "#404040"},
                     {"fill", "none"}});
  for (const double v : ticks.values) {
    // The baseline sits a third of the font below the tick so the digits centre on it.
    svg.WithText("text",
                 {{"class", "y-tick-label"},
                  {"x", Px(area.left - kTickLength - 3.0)},
                  {"y", Px(y(v) + kFontSize / 3)},
                  {"text-anchor", "end"}},
                 FormatTick(v, ticks));
  }
  if (!title.empty()) {
    const std::string x = Px(8.0 + kFontSize), mid = Px((area.top + area.bottom) / 2);
    svg.WithText("text",
                 {{"class", "y-axis-title"},
                  {"x", x},
                  {"y", mid},
                  {"text-anchor", "middle"},
                  {"transform", "rotate(-90 " + x + " " + mid + ")"}},
                 title);
  }
}

void DrawBaseline(SvgWriter& svg, const PlotArea& area, double y) {
  svg.Empty("path", {{"class", "baseline"},
                     {"d", "M" + Px(area.left) + "," + Px(y) + "H" + Px(area.right)},
                     {"stroke", "#404040"},
                     {"fill", "none"}});
}

void DrawNoData(SvgWriter& svg, const PlotArea& area) {
  svg.WithText("text",
               {{"class", "no-data"},
                {"x", Px((area.left + area.right) / 2)},
                {"y", Px((area.top + area.bottom) / 2)},
                {"text-anchor", "middle"},
                {"fill", "#808080"}},
               "no data");
}

double LegendWidth(const std::vector<LegendEntry>& entries) {
  double widest = 0.0;
  for (const LegendEntry& e : entries) widest = std::max(widest, TextWidth(e.name, kFontSize));
  return kSwatch + 6.0 + widest;
}

void DrawLegend(SvgWriter& svg, double x, double y, const std::vector<LegendEntry>& entries,
                Swatch swatch) {
  svg.Open("g", {{"class", "legend"}});
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double row = y + kLegendRow * (static_cast<double>(i) + 0.5);
    if (swatch == Swatch::kLine) {
      svg.Empty("path", {{"class", "legend-swatch"},
                         {"d", "M" + Px(x) + "," + Px(row) + "h" + Px(kSwatch)},
                         {"stroke", entries[i].colour},
                         {"stroke-width", "2"},
                         {"fill", "none"}});
    } else {
      svg.Empty("rect", {{"class", "legend-swatch"},
                         {"x", Px(x + 4.0)},
                         {"y", Px(row - 6.0)},
                         {"width", "12"},
                         {"height", "12"},
                         {"fill", entries[i].colour}});
    }
    svg.WithText(
        "text",
        {{"class", "legend-label"}, {"x", Px(x + kSwatch + 6.0)}, {"y", Px(row + kFontSize / 3)}},
        entries[i].name);
  }
  svg.Close("g");
}

}  // namespace humsynth::report::internal
