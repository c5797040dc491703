#include <gtest/gtest.h>
#include <humsynth/report/bar_chart.h>
#include <tinyxml2.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "report/xml_test_support.h"

namespace humsynth::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Lengths are written to 0.01 px: a written one is within 0.005 px of the exact one.
constexpr double kPx = 0.0051;

// Per-joint position errors, rms and max, with one joint not measured for max.
BarChart JointErrors() {
  BarChart chart;
  chart.title = "Joint position error";
  chart.categories = {"neck", "shoulder_l", "elbow_l", "wrist_l"};
  chart.y = {"error", "mm"};
  chart.series = {{"rms", {2.0, 4.5, 3.0, 1.0}, {0.5, 0.2, kNaN, 0.0}, ""},
                  {"max", {6.0, 9.0, kNaN, 2.5}, {}, ""}};
  return chart;
}

TEST(BarChart, IsWellFormedSvgWithOneRectPerFiniteValue) {
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(BarChartSvg(JointErrors()), doc));
  EXPECT_STREQ(doc.RootElement()->Name(), "svg");
  EXPECT_EQ(Elements(doc, "rect", "bar").size(), 7u);
  // Errors that are NaN or zero draw nothing.
  EXPECT_EQ(Elements(doc, "path", "error-bar").size(), 2u);
  EXPECT_EQ(Elements(doc, "text", "category-label").size(), 4u);
  EXPECT_EQ(Elements(doc, "text", "legend-label").size(), 2u);
}

TEST(BarChart, ValueAxisStartsAtZeroAndCoversValuePlusError) {
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(BarChartSvg(JointErrors()), doc));
  const std::vector<double> ticks = TextNumbers(doc, "y-tick-label");
  ASSERT_GE(ticks.size(), 3u);
  EXPECT_EQ(ticks.front(), 0.0);
  EXPECT_GE(ticks.back(), 9.0);
}

TEST(BarChart, BarHeightsAreProportionalToValues) {
  const BarChart chart = JointErrors();
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(BarChartSvg(chart), doc));
  const auto bars = Elements(doc, "rect", "bar");
  // Document order: category by category, series by series, skipping NaN.
  const std::vector<double> values = {2.0, 6.0, 4.5, 9.0, 3.0, 1.0, 2.5};
  ASSERT_EQ(bars.size(), values.size());
  const double px_per_mm = bars[3]->DoubleAttribute("height") / 9.0;
  for (std::size_t i = 0; i < bars.size(); ++i) {
    // The reference bar's own rounding scales with value / 9 ≤ 1, hence twice the tolerance.
    EXPECT_NEAR(bars[i]->DoubleAttribute("height"), values[i] * px_per_mm, 2 * kPx) << i;
  }
  // All bars stand on the same baseline.
  const double base = bars[0]->DoubleAttribute("y") + bars[0]->DoubleAttribute("height");
  for (const auto* bar : bars) {
    EXPECT_NEAR(bar->DoubleAttribute("y") + bar->DoubleAttribute("height"), base, 2 * kPx);
  }
  // Groups do not overlap: every bar starts after the previous one ends.
  for (std::size_t i = 1; i < bars.size(); ++i) {
    EXPECT_GE(bars[i]->DoubleAttribute("x"),
              bars[i - 1]->DoubleAttribute("x") + bars[i - 1]->DoubleAttribute("width"));
  }
}

TEST(BarChart, NegativeValuesHangBelowZero) {
  BarChart chart;
  chart.categories = {"a", "b"};
  chart.series = {{"", {3.0, -2.0}, {}, ""}};
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(BarChartSvg(chart), doc));
  const auto bars = Elements(doc, "rect", "bar");
  ASSERT_EQ(bars.size(), 2u);
  // The positive bar ends where the negative one starts: at zero.
  EXPECT_NEAR(bars[0]->DoubleAttribute("y") + bars[0]->DoubleAttribute("height"),
              bars[1]->DoubleAttribute("y"), 2 * kPx);
  EXPECT_LE(TextNumbers(doc, "y-tick-label").front(), -2.0);
  // One unnamed series: no legend.
  EXPECT_TRUE(Elements(doc, "g", "legend").empty());
}

TEST(BarChart, EscapesCategoriesAndTooltips) {
  BarChart chart;
  chart.title = "<errors> & \"more\"";
  chart.categories = {"hip <l> & \"r\""};
  chart.y = {"", "m"};
  chart.series = {{"rms & max", {0.25}, {}, ""}};
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(BarChartSvg(chart), doc));
  EXPECT_EQ(std::string(Elements(doc, "text", "category-label")[0]->GetText()),
            chart.categories[0]);
  EXPECT_EQ(std::string(Elements(doc, "rect", "bar")[0]->FirstChildElement("title")->GetText()),
            "hip <l> & \"r\" · rms & max: 0.25 m");
  EXPECT_EQ(std::string(Elements(doc, "text", "title")[0]->GetText()), chart.title);
}

TEST(BarChart, LongCategoryNamesAreSlanted) {
  BarChart chart = JointErrors();
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(BarChartSvg(chart), doc));
  EXPECT_EQ(Elements(doc, "text", "category-label")[0]->Attribute("transform"), nullptr);
  for (int i = 0; i < 10; ++i) {
    chart.categories.push_back("shoulder_joint_" + std::to_string(i));
    for (BarSeries& s : chart.series) s.values.push_back(1.0);
  }
  chart.series[0].errors.clear();
  ASSERT_TRUE(ParsesAsXml(BarChartSvg(chart), doc));
  for (const auto* label : Elements(doc, "text", "category-label")) {
    ASSERT_NE(label->Attribute("transform"), nullptr);
  }
}

TEST(BarChart, NothingFiniteSaysNoData) {
  BarChart chart;
  chart.categories = {"a"};
  chart.series = {{"rms", {kNaN}, {}, ""}};
  tinyxml2::XMLDocument doc;
  ASSERT_TRUE(ParsesAsXml(BarChartSvg(chart), doc));
  EXPECT_TRUE(Elements(doc, "rect", "bar").empty());
  EXPECT_EQ(Elements(doc, "text", "no-data").size(), 1u);
}

TEST(BarChart, RefusesSeriesThatDoNotMatchTheCategories) {
  BarChart chart = JointErrors();
  chart.series[1].values.pop_back();
  EXPECT_THROW(BarChartSvg(chart), std::invalid_argument);
  chart = JointErrors();
  chart.series[0].errors.push_back(1.0);
  EXPECT_THROW(BarChartSvg(chart), std::invalid_argument);
}

}  // namespace
}  // namespace humsynth::report
