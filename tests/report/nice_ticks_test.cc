#include <gtest/gtest.h>
#include <humsynth/report/nice_ticks.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace humsynth::report {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The promise of NiceTicks for one range, with both values in every message.
::testing::AssertionResult AreNice(const Ticks& ticks, double lo, double hi, int max_intervals) {
  if (ticks.values.size() < 2) return ::testing::AssertionFailure() << "fewer than 2 ticks";
  const double slack = 1e-9 * ticks.step;  // the header's "a billionth of a step"
  if (ticks.values.front() > lo + slack || ticks.values.back() < hi - slack) {
    return ::testing::AssertionFailure()
           << "ticks [" << ticks.values.front() << ", " << ticks.values.back() << "] miss data ["
           << lo << ", " << hi << "]";
  }
  const double mantissa = ticks.step / std::pow(10.0, ticks.exponent);
  bool nice = false;
  for (const double m : {1.0, 2.0, 5.0}) nice = nice || std::abs(mantissa - m) < 1e-9;
  if (!nice) return ::testing::AssertionFailure() << "step " << ticks.step << " is not 1, 2 or 5";
  // Each tick is one correctly rounded product or quotient, so neighbours differ from the step by
  // at most a few ulps of the largest tick.
  double largest = 0.0;
  for (const double v : ticks.values) largest = std::max(largest, std::abs(v));
  for (std::size_t i = 1; i < ticks.values.size(); ++i) {
    const double gap = ticks.values[i] - ticks.values[i - 1];
    if (std::abs(gap - ticks.step) > 4 * kEps * largest) {
      return ::testing::AssertionFailure() << "gap " << gap << " between ticks " << i - 1 << " and "
                                           << i << ", step " << ticks.step;
    }
  }
  const int intervals = static_cast<int>(ticks.values.size()) - 1;
  if (intervals * 2.5 < max_intervals * (1 - 1e-9) || intervals > max_intervals + 2) {
    return ::testing::AssertionFailure() << intervals << " intervals for at most " << max_intervals;
  }
  return ::testing::AssertionSuccess();
}

TEST(NiceTicks, RangeOnTicksGrowsNoInterval) {
  const Ticks ticks = NiceTicks(0.0, 10.0, 5);
  EXPECT_EQ(ticks.values, (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(ticks.step, 2.0);
  EXPECT_EQ(ticks.exponent, 0);
}

TEST(NiceTicks, DecimalTicksAreTheNearestDoubles) {
  // 3 × 0.1 is 0.30000000000000004; the tick must be 0.3 itself so labels and grids agree.
  const Ticks ticks = NiceTicks(0.0, 1.0, 10);
  ASSERT_EQ(ticks.values.size(), 11u);
  EXPECT_EQ(ticks.values[3], 0.3);
  EXPECT_EQ(ticks.values[7], 0.7);
  EXPECT_EQ(ticks.exponent, -1);
}

TEST(NiceTicks, EnclosesAnAwkwardRange) {
  const Ticks ticks = NiceTicks(-0.0123, 0.0871, 5);
  EXPECT_TRUE(AreNice(ticks, -0.0123, 0.0871, 5));
  EXPECT_EQ(ticks.step, 0.02);
  EXPECT_DOUBLE_EQ(ticks.values.front(), -0.02);
  EXPECT_DOUBLE_EQ(ticks.values.back(), 0.1);
}

TEST(NiceTicks, RandomRangesFromMicrometresToKilometres) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> exponent(-6.0, 4.0), unit(-1.0, 1.0);
  std::uniform_int_distribution<int> intervals(1, 12);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, exponent(rng));
    const double a = unit(rng) * scale, b = a + std::abs(unit(rng)) * scale;
    const int n = intervals(rng);
    EXPECT_TRUE(AreNice(NiceTicks(a, b, n), a, b, n)) << "trial " << trial;
  }
}

TEST(NiceTicks, PointRangeIsWidenedAroundIt) {
  for (const double v : {3.0, -250.0, 0.0, 1e-8}) {
    const Ticks ticks = NiceTicks(v, v, 5);
    EXPECT_LT(ticks.values.front(), v);
    EXPECT_GT(ticks.values.back(), v);
    EXPECT_TRUE(AreNice(ticks, v, v, 5));
  }
}

TEST(NiceTicks, RejectsWhatIsNotARange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(NiceTicks(nan, 1.0), std::invalid_argument);
  EXPECT_THROW(NiceTicks(0.0, inf), std::invalid_argument);
  EXPECT_THROW(NiceTicks(2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(NiceTicks(0.0, 1.0, 0), std::invalid_argument);
}

TEST(FormatTick, ShowsTheDecimalsTheStepNeeds) {
  const Ticks hundredths = NiceTicks(0.0, 0.3, 6);  // step 0.05
  ASSERT_EQ(hundredths.step, 0.05);
  EXPECT_EQ(FormatTick(0.25, hundredths), "0.25");
  EXPECT_EQ(FormatTick(0.2, hundredths), "0.20");
  const Ticks fives = NiceTicks(-12.0, 12.0, 5);  // step 5
  EXPECT_EQ(FormatTick(-10.0, fives), "-10");
}

TEST(FormatTick, ZeroHasNoSign) {
  const Ticks ticks = NiceTicks(-0.3, 0.3, 6);
  EXPECT_EQ(FormatTick(-1e-18, ticks), "0.0");
  EXPECT_EQ(FormatTick(-0.0, ticks), "0.0");
}

TEST(FormatTick, TinyStepsUseScientificNotation) {
  const Ticks ticks = NiceTicks(0.0, 1e-7, 5);  // step 2e-8
  EXPECT_EQ(FormatTick(ticks.values[1], ticks), "2e-08");
  const Ticks large = NiceTicks(2e9, 3e9, 5);
  EXPECT_EQ(FormatTick(2.2e9, large), "2.2e+09");
}

TEST(FormatTick, LabelsAreDistinctAndReadBackAsTheirTicks) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-9.0, 10.0), unit(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double scale = std::pow(10.0, exponent(rng));
    const double a = unit(rng) * scale, b = a + std::abs(unit(rng)) * scale;
    const Ticks ticks = NiceTicks(a, b, 6);
    std::set<std::string> labels;
    for (const double v : ticks.values) {
      const std::string label = FormatTick(v, ticks);
      labels.insert(label);
      // A label has every digit down to the step's own, so it is the tick to far within a step.
      EXPECT_NEAR(std::strtod(label.c_str(), nullptr), v, 1e-6 * ticks.step) << label;
    }
    EXPECT_EQ(labels.size(), ticks.values.size()) << "trial " << trial;
  }
}

}  // namespace
}  // namespace humsynth::report
