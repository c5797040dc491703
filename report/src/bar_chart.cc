#include <humsynth/report/bar_chart.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "internal/plot_layout.h"
#include "internal/svg_writer.h"

namespace humsynth::report {
namespace {

using internal::Px;

void Validate(const BarChart& chart) {
  if (chart.width < internal::kMinWidth || chart.height < internal::kMinHeight) {
    throw std::invalid_argument("BarChartSvg: expected at least 160 x 120 px, got " +
                                std::to_string(chart.width) + " x " + std::to_string(chart.height));
  }
  const std::size_t n = chart.categories.size();
  for (const BarSeries& s : chart.series) {
    if (s.values.size() != n || (!s.errors.empty() && s.errors.size() != n)) {
      throw std::invalid_argument("BarChartSvg: series '" + s.name + "' has " +
                                  std::to_string(s.values.size()) + " values and " +
                                  std::to_string(s.errors.size()) + " errors, expected " +
                                  std::to_string(n) + " (one per category)");
    }
  }
}

double ErrorOf(const BarSeries& s, std::size_t category) {
  if (s.errors.empty() || !std::isfinite(s.errors[category])) return 0.0;
  return std::abs(s.errors[category]);
}

}  // namespace

std::string BarChartSvg(const BarChart& chart) {
  Validate(chart);
  // Bars grow from zero, so zero is always on the axis.
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (const BarSeries& s : chart.series) {
    for (std::size_t c = 0; c < s.values.size(); ++c) {
      if (!std::isfinite(s.values[c])) continue;
      any = true;
      lo = std::min(lo, s.values[c] - ErrorOf(s, c));
      hi = std::max(hi, s.values[c] + ErrorOf(s, c));
    }
  }
  if (lo == 0.0 && hi == 0.0) hi = 1.0;

  std::vector<std::string> colours;
  bool named = false;
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const BarSeries& s = chart.series[i];
    colours.push_back(s.colour.empty() ? std::string(internal::PaletteColour(i)) : s.colour);
    named = named || !s.name.empty();
  }
  std::vector<internal::LegendEntry> legend;
  for (std::size_t i = 0; (named || chart.series.size() > 1) && i < chart.series.size(); ++i) {
    legend.push_back({chart.series[i].name, colours[i]});
  }

  // Category labels are slanted when they would run into each other. That changes the bottom
  // margin and so the value axis, which sets the left margin, so decide on a first guess of the
  // width (a typical value-axis margin).
  const double legend_margin = legend.empty() ? 20.0 : internal::LegendWidth(legend) + 24.0;
  const std::size_t n = chart.categories.size();
  double widest_label = 0.0;
  for (const std::string& c : chart.categories) {
    widest_label = std::max(widest_label, internal::TextWidth(c, internal::kFontSize));
  }
  const double guessed_slot = (chart.width - 70.0 - legend_margin) / std::max<std::size_t>(n, 1);
  const bool slanted = widest_label > 0.9 * guessed_slot;
  const double label_depth =
      slanted ? widest_label * std::sqrt(0.5) + internal::kFontSize : internal::kFontSize + 4.0;

  const std::string y_title = internal::AxisTitle(chart.y.label, chart.y.unit);
  internal::PlotArea area{0.0, internal::TitleMargin(chart.title), 0.0,
                          chart.height - 10.0 - std::min(label_depth, 0.4 * chart.height)};
  const Ticks ticks =
      NiceTicks(lo, hi, internal::IntervalsFor(area.height(), 4 * internal::kFontSize));
  area.left = internal::ValueAxisMargin(ticks, y_title);
  area.right = std::max(chart.width - legend_margin, area.left + 0.4 * chart.width);
  const internal::Scale y{ticks.values.front(), ticks.values.back(), area.bottom, area.top};

  internal::SvgWriter svg(chart.width, chart.height, internal::kFontSize, chart.title);
  internal::DrawTitle(svg, chart.width, chart.title);
  internal::DrawValueAxis(svg, area, ticks, y, y_title);
  if (!any) internal::DrawNoData(svg, area);

  const double slot = area.width() / std::max<std::size_t>(n, 1);
  const double bar = 0.8 * slot / std::max<std::size_t>(chart.series.size(), 1);
  const double gap = bar > 4.0 ? 1.0 : 0.0;  // keeps neighbouring bars apart when there's room
  const double whisker = std::min(0.25 * bar, 5.0);
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const BarSeries& series = chart.series[s];
      const double v = series.values[c];
      if (!std::isfinite(v)) continue;
      const double left = area.left + slot * (static_cast<double>(c) + 0.1) + bar * s;
      const double top = y(std::max(v, 0.0)), bottom = y(std::min(v, 0.0));
      const double e = ErrorOf(series, c);
      std::string tooltip = chart.categories[c];
      if (!series.name.empty()) tooltip += " · " + series.name;
      tooltip += ": " + internal::Short(v);
      if (e > 0.0) tooltip += " ± " + internal::Short(e);
      if (!chart.y.unit.empty()) tooltip += " " + chart.y.unit;
      svg.WithTooltip("rect",
                      {{"class", "bar"},
                       {"x", Px(left + gap / 2)},
                       {"y", Px(top)},
                       {"width", Px(bar - gap)},
                       {"height", Px(bottom - top)},
                       {"fill", colours[s]}},
                      tooltip);
      if (e > 0.0) {
        const std::string cx = Px(left + bar / 2), low = Px(y(v - e)), high = Px(y(v + e));
        const std::string cap = "h" + Px(2 * whisker);
        const std::string d = "M" + cx + "," + low + "V" + high + "M" +
                              Px(left + bar / 2 - whisker) + "," + low + cap + "M" +
                              Px(left + bar / 2 - whisker) + "," + high + cap;
        svg.Empty("path",
                  {{"class", "error-bar"}, {"d", d}, {"stroke", "#202020"}, {"fill", "none"}});
      }
    }
  }
  internal::DrawBaseline(svg, area, y(0.0));

  for (std::size_t c = 0; c < n; ++c) {
    const std::string x = Px(area.left + slot * (static_cast<double>(c) + 0.5));
    const std::string label_y = Px(area.bottom + internal::kFontSize + 4.0);
    if (slanted) {
      svg.WithText("text",
                   {{"class", "category-label"},
                    {"x", x},
                    {"y", label_y},
                    {"text-anchor", "end"},
                    {"transform", "rotate(-45 " + x + " " + label_y + ")"}},
                   chart.categories[c]);
    } else {
      svg.WithText(
          "text",
          {{"class", "category-label"}, {"x", x}, {"y", label_y}, {"text-anchor", "middle"}},
          chart.categories[c]);
    }
  }
  if (!legend.empty()) {
    internal::DrawLegend(svg, area.right + 14.0, area.top, legend, internal::Swatch::kBox);
  }
  return std::move(svg).Finish();
}

}  // namespace humsynth::report
