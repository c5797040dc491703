#include <humsynth/report/line_plot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "internal/plot_layout.h"
#include "internal/svg_writer.h"

namespace humsynth::report {
namespace {

using internal::Px;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  bool empty() const { return lo > hi; }
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

void Validate(const LinePlot& plot) {
  if (plot.width < internal::kMinWidth || plot.height < internal::kMinHeight) {
    throw std::invalid_argument("LinePlotSvg: expected at least 160 x 120 px, got " +
                                std::to_string(plot.width) + " x " + std::to_string(plot.height));
  }
  for (const Series& s : plot.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("LinePlotSvg: series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x values but " +
                                  std::to_string(s.y.size()) + " y values");
    }
  }
}

// The path data of one series: a new subpath ("M") after every gap.
std::string SeriesPath(const Series& s, const internal::Scale& x, const internal::Scale& y) {
  std::string d;
  int run = 0;  // samples drawn since the last gap
  const auto end_run = [&] {
    // A lone sample is a zero-length subpath; with round caps it shows as a dot.
    if (run == 1) d += "h0";
    run = 0;
  };
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      end_run();
      continue;
    }
    d += run == 0 ? 'M' : 'L';
    d += Px(x(s.x[i]));
    d += ',';
    d += Px(y(s.y[i]));
    ++run;
  }
  end_run();
  return d;
}

}  // namespace

std::string LinePlotSvg(const LinePlot& plot) {
  Validate(plot);
  Range xs, ys;
  for (const Series& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xs.add(s.x[i]);
        ys.add(s.y[i]);
      }
    }
  }
  const bool no_data = xs.empty();
  if (no_data) xs = ys = Range{0.0, 1.0};

  std::vector<internal::LegendEntry> legend;
  std::vector<std::string> colours;
  bool named = false;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const Series& s = plot.series[i];
    colours.push_back(s.colour.empty() ? std::string(internal::PaletteColour(i)) : s.colour);
    named = named || !s.name.empty();
  }
  for (std::size_t i = 0; named && i < plot.series.size(); ++i) {
    legend.push_back({plot.series[i].name, colours[i]});
  }

  const std::string x_title = internal::AxisTitle(plot.x.label, plot.x.unit);
  const std::string y_title = internal::AxisTitle(plot.y.label, plot.y.unit);
  // The value axis' labels set the left margin, so its ticks come first; the x ticks then get
  // the width that is left.
  internal::PlotArea area{0.0, internal::TitleMargin(plot.title), 0.0,
                          plot.height - (x_title.empty() ? 26.0 : 26.0 + internal::kFontSize + 8)};
  const Ticks y_ticks =
      NiceTicks(ys.lo, ys.hi, internal::IntervalsFor(area.height(), 4 * internal::kFontSize));
  area.left = internal::ValueAxisMargin(y_ticks, y_title);
  area.right = plot.width - (legend.empty() ? 20.0 : internal::LegendWidth(legend) + 24.0);
  area.right = std::max(area.right, area.left + 0.4 * plot.width);
  const Ticks x_ticks = NiceTicks(xs.lo, xs.hi, internal::IntervalsFor(area.width(), 80.0));

  const internal::Scale x{x_ticks.values.front(), x_ticks.values.back(), area.left, area.right};
  const internal::Scale y{y_ticks.values.front(), y_ticks.values.back(), area.bottom, area.top};

  internal::SvgWriter svg(plot.width, plot.height, internal::kFontSize, plot.title);
  internal::DrawTitle(svg, plot.width, plot.title);
  internal::DrawValueAxis(svg, area, y_ticks, y, y_title);
  internal::DrawBaseline(svg, area, area.bottom);

  std::string marks;
  for (const double v : x_ticks.values) {
    marks += "M" + Px(x(v)) + "," + Px(area.bottom) + "v" + Px(internal::kTickLength);
  }
  svg.Empty("path", {{"class", "x-ticks"}, {"d", marks}, {"stroke", "#404040"}, {"fill", "none"}});
  for (const double v : x_ticks.values) {
    svg.WithText("text",
                 {{"class", "x-tick-label"},
                  {"x", Px(x(v))},
                  {"y", Px(area.bottom + internal::kTickLength + internal::kFontSize + 2)},
                  {"text-anchor", "middle"}},
                 FormatTick(v, x_ticks));
  }
  if (!x_title.empty()) {
    svg.WithText("text",
                 {{"class", "x-axis-title"},
                  {"x", Px((area.left + area.right) / 2)},
                  {"y", Px(plot.height - 8.0)},
                  {"text-anchor", "middle"}},
                 x_title);
  }

  if (no_data) internal::DrawNoData(svg, area);
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    // Named, because the attribute list below only views its strings.
    const std::string d = SeriesPath(plot.series[i], x, y);
    const internal::Attributes attributes = {
        {"class", "series"},        {"d", d},
        {"fill", "none"},           {"stroke", colours[i]},
        {"stroke-width", "1.5"},    {"stroke-linejoin", "round"},
        {"stroke-linecap", "round"}};
    if (plot.series[i].name.empty()) {
      svg.Empty("path", attributes);
    } else {
      svg.WithTooltip("path", attributes, plot.series[i].name);
    }
  }
  if (!legend.empty()) {
    internal::DrawLegend(svg, area.right + 14.0, area.top, legend, internal::Swatch::kLine);
  }
  return std::move(svg).Finish();
}

}  // namespace humsynth::report
