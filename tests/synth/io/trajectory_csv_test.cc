#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/io/trajectory_csv.h>
#include <humsynth/synth/model/trajectory.h>
#include <humsynth/synth/synthetic/performer.h>

#include <cmath>
#include <sstream>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using humsynth::testing::ThrowsInputErrorWith;
using ::testing::HasSubstr;

constexpr const char* kHeader =
    "time,root_x,root_y,root_z,root_qw,root_qx,root_qy,root_qz,knee_l_1,knee_l_2\n";

TEST(TrajectoryReader, RoundTripsTheWriterExactly) {
  PerformerOptions options;
  options.frames = 12;
  Trajectory written = GeneratePerformer(options).truth_trajectory;
  // Unknown values: a hinge cell and a whole root, as synthesis writes them.
  written.angles[3 * written.hinges.size() + 5] = std::nan("");
  const double nan = std::nan("");
  written.root[7] = DualQuaterniond(Eigen::Quaterniond(nan, nan, nan, nan),
                                    Eigen::Quaterniond(nan, nan, nan, nan));
  const Trajectory read = ParseTrajectory(TrajectoryToCsv(written), "trajectory.csv");
  ASSERT_EQ(read.hinges, written.hinges);
  ASSERT_EQ(read.FrameCount(), written.FrameCount());
  EXPECT_EQ(read.time_s, written.time_s);
  for (std::size_t i = 0; i < written.angles.size(); ++i) {
    if (std::isnan(written.angles[i])) {
      EXPECT_TRUE(std::isnan(read.angles[i])) << i;
    } else {
      EXPECT_EQ(read.angles[i], written.angles[i]) << i;  // 17 digits round-trip a double
    }
  }
  for (int f = 0; f < written.FrameCount(); ++f) {
    if (f == 7) {
      EXPECT_TRUE(std::isnan(read.root[f].rotation().w()));
      continue;
    }
    // Position and rotation round-trip; the dual part is recomputed from them, so equal to a
    // few ulps of the 1-2 m translation.
    EXPECT_TRUE(humsynth::testing::DqNear(read.root[f], written.root[f], 1e-15)) << f;
  }
}

TEST(TrajectoryReader, AcceptsCrLfAndBlankTrailingLines) {
  const std::string text = std::string(kHeader) + "0,0,0,1,1,0,0,0,0.5,\r\n\r\n\n";
  const Trajectory t = ParseTrajectory(text, "t.csv");
  ASSERT_EQ(t.FrameCount(), 1);
  EXPECT_EQ(t.Angle(0, 0), 0.5);
  EXPECT_TRUE(std::isnan(t.Angle(0, 1)));
}

TEST(TrajectoryReader, WrongHeaderNamesTheColumn) {
  EXPECT_TRUE(ThrowsInputErrorWith(
      [] { ParseTrajectory("time,root_x,root_y,root_z,root_qx,root_qw\n", "t.csv"); },
      {"t.csv", "line 1, column 5", "expected 'root_qw'", "got 'root_qx'"}));
  EXPECT_TRUE(ThrowsInputErrorWith(
      [] {
        ParseTrajectory("time,root_x,root_y,root_z,root_qw,root_qx,root_qy,root_qz,a,a\n", "t.csv");
      },
      {"line 1, column 10", "not used before"}));
  EXPECT_TRUE(ThrowsInputErrorWith([] { ParseTrajectory("", "t.csv"); }, {"t.csv", "line 1"}));
}

TEST(TrajectoryReader, NonNumberNamesLineColumnAndText) {
  const std::string text =
      std::string(kHeader) + "0,0,0,1,1,0,0,0,0.1,0.2\n" + "0.1,0,0,1,1,0,0,0,0.1,abc\n";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseTrajectory(text, "t.csv"); },
                                   {"t.csv: line 3, column 10 (knee_l_2)", "'abc'"}));
  const std::string inf = std::string(kHeader) + "0,0,0,1,1,0,0,0,inf,0\n";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseTrajectory(inf, "t.csv"); },
                                   {"line 2, column 9 (knee_l_1)", "'inf'"}));
}

TEST(TrajectoryReader, WrongCellCountNamesTheLine) {
  const std::string text = std::string(kHeader) + "0,0,0,1,1,0,0,0,0.1\n";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseTrajectory(text, "t.csv"); },
                                   {"t.csv: line 2", "expected 10 cells", "got 9"}));
}

TEST(TrajectoryReader, NonUnitOrPartlyEmptyRootIsAnError) {
  const std::string scaled = std::string(kHeader) + "0,0,0,1,2,0,0,0,0,0\n";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseTrajectory(scaled, "t.csv"); },
                                   {"line 2, column 5 (root_qw)", "norm 2", "unit quaternion"}));
  const std::string partial = std::string(kHeader) + "0,0,0,1,,0,0,0,0,0\n";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseTrajectory(partial, "t.csv"); },
                                   {"line 2, column 5 (root_qw)", "all seven or none"}));
}

TEST(TrajectoryReader, TimeMustIncrease) {
  const std::string text =
      std::string(kHeader) + "0.1,0,0,1,1,0,0,0,0,0\n" + "0.1,0,0,1,1,0,0,0,0,0\n";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { ParseTrajectory(text, "t.csv"); },
                                   {"line 3, column 1 (time)", "does not increase"}));
}

TEST(TrajectoryReader, MissingFileIsInputError) {
  EXPECT_TRUE(ThrowsInputErrorWith([] { ReadTrajectory("/nonexistent/trajectory.csv"); },
                                   {"/nonexistent/trajectory.csv"}));
}

TEST(Trajectory, CsvHasTheDesignedHeaderAndEmptyCellsForUnknowns) {
  Trajectory t;
  t.hinges = {"neck_1", "wrist_l"};
  t.time_s = {0.0, 0.5};
  t.root = {DualQuaterniond::Identity(),
            DualQuaterniond::FromTranslation(Eigen::Vector3d(0.1, 0.2, 0.3))};
  t.angles = {0.0, 0.25, std::nan(""), -1.0 / 3.0};
  std::istringstream csv(TrajectoryToCsv(t));
  std::string header, row0, row1;
  std::getline(csv, header);
  std::getline(csv, row0);
  std::getline(csv, row1);
  EXPECT_EQ(header, "time,root_x,root_y,root_z,root_qw,root_qx,root_qy,root_qz,neck_1,wrist_l");
  EXPECT_EQ(row0, "0,0,0,0,1,0,0,0,0,0.25");
  EXPECT_THAT(row1, HasSubstr(",,"));                    // the NaN
  EXPECT_THAT(row1, HasSubstr("-0.33333333333333331"));  // 17 digits
}

}  // namespace
}  // namespace humsynth::synth
