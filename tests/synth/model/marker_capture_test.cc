#include <gtest/gtest.h>
#include <humsynth/synth/model/marker_capture.h>

#include <cmath>
#include <string>
#include <vector>

namespace humsynth::synth {
namespace {

MarkerCapture CaptureWithLabels(const std::vector<std::string>& labels) {
  MarkerCapture c;
  c.path = "x.c3d";
  c.labels = labels;
  c.types.assign(labels.size(), PointType::kMarker);
  return c;
}

TEST(MarkerCapture, MarkerLabelDropsTheSubjectPrefix) {
  EXPECT_EQ(MarkerLabel("Subject:LASI"), "LASI");
  EXPECT_EQ(MarkerLabel("a:b:RASI"), "RASI");
  EXPECT_EQ(MarkerLabel("C7"), "C7");
  EXPECT_EQ(MarkerLabel("Subject:"), "");
}

TEST(MarkerCapture, MarkerIndexFindsTheFirstMarkerByItsLabel) {
  const MarkerCapture c = CaptureWithLabels({"Subject:LASI", "RASI", "LASI"});
  EXPECT_EQ(c.MarkerIndex("LASI"), 0);
  EXPECT_EQ(c.MarkerIndex("RASI"), 1);
  EXPECT_EQ(c.MarkerIndex("Subject:LASI"), -1);  // labels are matched without the prefix
  EXPECT_EQ(c.MarkerIndex("C7"), -1);
}

TEST(MarkerCapture, PlugInGaitOutputsAreNeverMarkers) {
  MarkerCapture c = CaptureWithLabels({"LKneeAngles", "LASI"});
  c.types[0] = PointType::kAngle;
  c.labels[0] = "LASI";  // even an output that shares a marker's name is not taken
  EXPECT_EQ(c.MarkerIndex("LASI"), 1);
}

TEST(MarkerCapture, FramesAndVisibility) {
  MarkerCapture c = CaptureWithLabels({"A", "B"});
  c.positions = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Constant(std::nan("")),
                 Eigen::Vector3d(4, 5, 6), Eigen::Vector3d(7, 8, 9)};
  EXPECT_EQ(c.FrameCount(), 2);
  EXPECT_EQ(c.PointCount(), 2);
  EXPECT_TRUE(c.Visible(0, 0));
  EXPECT_FALSE(c.Visible(0, 1));
  EXPECT_EQ(c.position(1, 0), Eigen::Vector3d(4, 5, 6));  // frame-major
  EXPECT_EQ(MarkerCapture{}.FrameCount(), 0);
}

}  // namespace
}  // namespace humsynth::synth
