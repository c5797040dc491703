#include <gtest/gtest.h>
#include <humsynth/report/line_plot.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "report/xml_test_support.h"

namespace humsynth::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Coordinates are written to 0.01 px, so a written one is within 0.005 px of the exact one; two
// of them (a point and a reference) differ from the exact difference by at most 0.01 px.
constexpr double kPx = 0.0101;

Series Wave(const std::string& name, double offset, int samples) {
  Series s;
  s.name = name;
  for (int i = 0; i < samples; ++i) {
    s.x.push_back(0.05 * i);
    s.y.push_back(offset + 0.03 * std::sin(0.4 * i));
  }
  return s;
}

LinePlot TrackingPlot() {
  LinePlot plot;
  plot.title = "Tracking error per chain";
  plot.x = {"time", "s"};
  plot.y = {"position error", "m"};
  plot.series = {Wave("arm_l", 0.01, 100), Wave("arm_r", 0.02, 100), Wave("leg_l", 0.05, 100)};
  return plot;
}

TEST(LinePlot, IsWellFormedSvgWithOnePathPerSeries) {
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(LinePlotSvg(TrackingPlot()), doc));
  const tinyxml2::XMLElement* root = doc.RootElement();
  EXPECT_STREQ(root->Name(), "svg");
  EXPECT_STREQ(root->Attribute("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_STREQ(root->Attribute("width"), "720");
  ASSERT_EQ(Elements(doc, "path", "series").size(), 3u);
  EXPECT_EQ(Elements(doc, "text", "legend-label").size(), 3u);
  // A continuous series is one subpath through every sample.
  const auto subpaths = Subpaths(Elements(doc, "path", "series")[0]->Attribute("d"));
  ASSERT_EQ(subpaths.size(), 1u);
  EXPECT_EQ(subpaths[0].size(), 100u);
}

TEST(LinePlot, TicksCoverTheData) {
  const LinePlot plot = TrackingPlot();
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(LinePlotSvg(plot), doc));
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const Series& s : plot.series) {
    x_lo = std::min(x_lo, *std::min_element(s.x.begin(), s.x.end()));
    x_hi = std::max(x_hi, *std::max_element(s.x.begin(), s.x.end()));
    y_lo = std::min(y_lo, *std::min_element(s.y.begin(), s.y.end()));
    y_hi = std::max(y_hi, *std::max_element(s.y.begin(), s.y.end()));
  }
  const std::vector<double> x_ticks = TextNumbers(doc, "x-tick-label");
  const std::vector<double> y_ticks = TextNumbers(doc, "y-tick-label");
  ASSERT_GE(x_ticks.size(), 3u);
  ASSERT_GE(y_ticks.size(), 3u);
  EXPECT_LE(x_ticks.front(), x_lo);
  EXPECT_GE(x_ticks.back(), x_hi);
  EXPECT_LE(y_ticks.front(), y_lo);
  EXPECT_GE(y_ticks.back(), y_hi);
  EXPECT_TRUE(std::is_sorted(x_ticks.begin(), x_ticks.end()));
  EXPECT_TRUE(std::is_sorted(y_ticks.begin(), y_ticks.end()));
}

TEST(LinePlot, SamplesLandWhereTheAxesSayTheyAre) {
  LinePlot plot;
  plot.series = {{"", {0.0, 1.0, 2.5, 4.0}, {10.0, 20.0, 15.0, 40.0}, ""}};
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(LinePlotSvg(plot), doc));
  // The pixel of every x tick is its label's x; the pixel of every y tick is its grid line's y.
  const std::vector<double> x_ticks = TextNumbers(doc, "x-tick-label");
  std::vector<double> x_px;
  for (const auto* e : Elements(doc, "text", "x-tick-label"))
    x_px.push_back(e->DoubleAttribute("x"));
  const std::vector<double> y_ticks = TextNumbers(doc, "y-tick-label");
  std::vector<double> y_px;
  for (const auto& line : Subpaths(Elements(doc, "path", "grid")[0]->Attribute("d"))) {
    y_px.push_back(line[0].second);
  }
  ASSERT_EQ(y_px.size(), y_ticks.size());
  const auto map = [](double v, const std::vector<double>& ticks, const std::vector<double>& px) {
    return px.front() +
           (v - ticks.front()) / (ticks.back() - ticks.front()) * (px.back() - px.front());
  };
  const auto points = Subpaths(Elements(doc, "path", "series")[0]->Attribute("d"));
  ASSERT_EQ(points.size(), 1u);
  ASSERT_EQ(points[0].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(points[0][i].first, map(plot.series[0].x[i], x_ticks, x_px), kPx) << i;
    EXPECT_NEAR(points[0][i].second, map(plot.series[0].y[i], y_ticks, y_px), kPx) << i;
  }
  // Unnamed series: no legend.
  EXPECT_TRUE(Elements(doc, "g", "legend").empty());
}

TEST(LinePlot, NaNBreaksTheLineIntoTwo) {
  LinePlot plot;
  plot.series = {{"knee_l", {0, 1, 2, 3, 4}, {0.0, 1.0, kNaN, 2.0, 3.0}, ""}};
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(LinePlotSvg(plot), doc));
  ASSERT_EQ(Elements(doc, "path", "series").size(), 1u);
  const auto subpaths = Subpaths(Elements(doc, "path", "series")[0]->Attribute("d"));
  ASSERT_EQ(subpaths.size(), 2u);
  EXPECT_EQ(subpaths[0].size(), 2u);
  EXPECT_EQ(subpaths[1].size(), 2u);
}

TEST(LinePlot, InfiniteAndNaNTimesAreGapsAndALoneSampleIsADot) {
  const double inf = std::numeric_limits<double>::infinity();
  LinePlot plot;
  plot.series = {{"s", {0, 1, kNaN, 3, 4, 5, 6}, {0.0, 1.0, 1.0, 2.0, inf, 3.0, 3.5}, ""}};
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(LinePlotSvg(plot), doc));
  const std::string d = Elements(doc, "path", "series")[0]->Attribute("d");
  const auto subpaths = Subpaths(d);
  ASSERT_EQ(subpaths.size(), 3u) << d;
  EXPECT_EQ(subpaths[1].size(), 1u);
  EXPECT_NE(d.find("h0"), std::string::npos) << d;
  // The value axis ends near the finite data, not at the infinity.
  EXPECT_LE(TextNumbers(doc, "y-tick-label").back(), 4.0);
}

TEST(LinePlot, EscapesTextInTitlesNamesAndUnits) {
  LinePlot plot;
  plot.title = R"(Hinge <angles> & "torques" 'l')";
  plot.x = {"t", "<s>"};
  plot.y = {"q&a", ""};
  plot.series = {{"knee <l> & \"r\"", {0, 1}, {0, 1}, ""}};
  const std::string svg = LinePlotSvg(plot);
  EXPECT_EQ(svg.find("<angles>"), std::string::npos);
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(svg, doc));
  EXPECT_EQ(std::string(doc.RootElement()->FirstChildElement("title")->GetText()), plot.title);
  EXPECT_EQ(std::string(Elements(doc, "text", "title")[0]->GetText()), plot.title);
  EXPECT_EQ(std::string(Elements(doc, "text", "x-axis-title")[0]->GetText()), "t (<s>)");
  EXPECT_EQ(std::string(Elements(doc, "text", "y-axis-title")[0]->GetText()), "q&a");
  EXPECT_EQ(std::string(Elements(doc, "text", "legend-label")[0]->GetText()), plot.series[0].name);
}

TEST(LinePlot, NothingFiniteSaysNoData) {
  LinePlot plot;
  plot.series = {{"lost", {0, 1}, {kNaN, kNaN}, ""}};
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(LinePlotSvg(plot), doc));
  EXPECT_EQ(Elements(doc, "text", "no-data").size(), 1u);
  EXPECT_TRUE(Subpaths(Elements(doc, "path", "series")[0]->Attribute("d")).empty());
  plot.series.clear();
  ASSERT_TRUE(ParsesAsXml(LinePlotSvg(plot), doc));
  EXPECT_EQ(Elements(doc, "text", "no-data").size(), 1u);
}

TEST(LinePlot, RefusesMismatchedSeriesAndTinySizes) {
  LinePlot plot;
  plot.series = {{"s", {0, 1, 2}, {0, 1}, ""}};
  EXPECT_THROW(LinePlotSvg(plot), std::invalid_argument);
  plot.series.clear();
  plot.width = 100;
  EXPECT_THROW(LinePlotSvg(plot), std::invalid_argument);
}

TEST(LinePlot, ColoursComeFromThePaletteUnlessGiven) {
  LinePlot plot = TrackingPlot();
  plot.series[1].colour = "rebeccapurple";
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(LinePlotSvg(plot), doc));
  const auto paths = Elements(doc, "path", "series");
  EXPECT_STREQ(paths[1]->Attribute("stroke"), "rebeccapurple");
  EXPECT_STRNE(paths[0]->Attribute("stroke"), paths[2]->Attribute("stroke"));
}

}  // namespace
}  // namespace humsynth::report
