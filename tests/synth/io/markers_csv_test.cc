#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/io/markers_csv.h>

#include <cmath>
#include <limits>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using humsynth::testing::ThrowsInputErrorWith;

// Three frames of two markers at 100 Hz, the second hidden in frame 1; numbers with no short
// decimal form, so only 17 digits bring them back.
WorldMarkers TwoMarkers() {
  WorldMarkers m;
  m.rate_hz = 100.0;
  m.labels = {"L.ASI", "R ASI"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int f = 0; f < 3; ++f) {
    m.positions.push_back(Eigen::Vector3d(0.1 + f / 3.0, -std::sqrt(2.0), 1.0 / 7.0));
    m.positions.push_back(f == 1 ? Eigen::Vector3d(nan, nan, nan)
                                 : Eigen::Vector3d(std::exp(-f), 0.3, 2.0 / 3.0));
  }
  return m;
}

std::vector<SkeletonMarker> OnModel() {
  return {{"L.ASI", "pelvis", Eigen::Vector3d::Zero(), "marker_L.ASI"},
          {"R ASI", "pelvis", Eigen::Vector3d::Zero(), "marker_R_ASI"}};
}

TEST(MarkersCsv, RoundTripsExactlyUnderTheSiteNames) {
  const WorldMarkers written = TwoMarkers();
  const std::string text = MarkersToCsv(written, OnModel());
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "time,L.ASI_x,L.ASI_y,L.ASI_z,R_ASI_x,R_ASI_y,R_ASI_z");
  EXPECT_NE(text.find("\n0.01,"), std::string::npos);  // frame / rate, as segments.csv
  EXPECT_NE(text.find(",,,\n"), std::string::npos);    // the hidden marker: empty cells
  std::vector<double> times;
  const WorldMarkers read = ParseMarkersCsv(text, "markers.csv", &times);
  EXPECT_EQ(read.labels, (std::vector<std::string>{"L.ASI", "R_ASI"}));
  ASSERT_EQ(read.FrameCount(), 3);
  EXPECT_NEAR(read.rate_hz, 100.0, 1e-9);
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.01, 0.02}));
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(read.position(f, 0), written.position(f, 0)) << f;  // bit-exact: 17 digits
    EXPECT_EQ(read.Visible(f, 1), written.Visible(f, 1)) << f;
    if (written.Visible(f, 1)) {
      EXPECT_EQ(read.position(f, 1), written.position(f, 1)) << f;
    }
  }
}

TEST(MarkersCsv, AMarkerTheCaptureLacksIsEmptyThroughout) {
  std::vector<SkeletonMarker> on_model = OnModel();
  on_model.push_back({"C7", "thorax", Eigen::Vector3d::Zero(), "marker_C7"});
  const WorldMarkers read = ParseMarkersCsv(MarkersToCsv(TwoMarkers(), on_model), "m.csv");
  ASSERT_EQ(read.MarkerCount(), 3);
  for (int f = 0; f < 3; ++f) EXPECT_FALSE(read.Visible(f, 2)) << f;
  on_model.back().site = "marker_R_ASI";
  EXPECT_THROW(MarkersToCsv(TwoMarkers(), on_model), std::invalid_argument);
}

TEST(MarkersCsv, AHeaderThatDoesNotFitNamesTheColumn) {
  EXPECT_TRUE(ThrowsInputErrorWith([] { ParseMarkersCsv("t,a_x,a_y,a_z\n", "m.csv"); },
                                   {"m.csv: line 1, column 1", "expected 'time'", "got 't'"}));
  EXPECT_TRUE(ThrowsInputErrorWith([] { ParseMarkersCsv("time,a_x,a_y\n", "m.csv"); },
                                   {"m.csv: line 1, column 4", "three columns per marker"}));
  EXPECT_TRUE(ThrowsInputErrorWith([] { ParseMarkersCsv("time,a_y,a_x,a_z\n", "m.csv"); },
                                   {"m.csv: line 1, column 2", "'<marker>_x'", "got 'a_y'"}));
  EXPECT_TRUE(ThrowsInputErrorWith([] { ParseMarkersCsv("time,a_x,b_y,a_z\n", "m.csv"); },
                                   {"m.csv: line 1, column 3", "expected 'a_y'", "got 'b_y'"}));
  EXPECT_TRUE(
      ThrowsInputErrorWith([] { ParseMarkersCsv("time,a_x,a_y,a_z,a_x,a_y,a_z\n", "m.csv"); },
                           {"m.csv: line 1, column 5", "each marker once"}));
  EXPECT_TRUE(ThrowsInputErrorWith([] { ParseMarkersCsv("\n", "m.csv"); }, {"m.csv: line 1"}));
}

TEST(MarkersCsv, BadCellsNameLineAndColumn) {
  const std::string header = "time,a_x,a_y,a_z\n";
  EXPECT_TRUE(
      ThrowsInputErrorWith([&] { ParseMarkersCsv(header + "0,1,2,3\n0.01,1,2e,3\n", "m.csv"); },
                           {"m.csv: line 3, column 3 (a_y)", "'2e' is not a finite number"}));
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseMarkersCsv(header + "0,1,2\n", "m.csv"); },
                                   {"m.csv: line 2", "expected 4 cells", "got 3"}));
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseMarkersCsv(header + "0,1,2,3,4\n", "m.csv"); },
                                   {"m.csv: line 2", "expected 4 cells", "got 5"}));
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseMarkersCsv(header + "0,1,,3\n", "m.csv"); },
                                   {"m.csv: line 2, column 3 (a_y)", "all three or none"}));
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseMarkersCsv(header + ",1,2,3\n", "m.csv"); },
                                   {"m.csv: line 2, column 1 (time)", "empty"}));
  EXPECT_TRUE(
      ThrowsInputErrorWith([&] { ParseMarkersCsv(header + "0.02,1,2,3\n0.01,1,2,3\n", "m.csv"); },
                           {"m.csv: line 3, column 1 (time)", "does not increase"}));
  // An empty position is a missing marker, not an error.
  EXPECT_FALSE(ParseMarkersCsv(header + "0,,,\n", "m.csv").Visible(0, 0));
}

}  // namespace
}  // namespace humsynth::synth
