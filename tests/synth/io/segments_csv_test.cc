#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/synthetic/performer.h>
#include <humsynth/synth/io/segments_csv.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using humsynth::testing::ThrowsInputErrorWith;

std::string Header(const std::vector<std::string>& segments) {
  std::string h = "time";
  for (const std::string& s : segments) {
    for (const char* c : {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}) h += "," + s + c;
  }
  return h + "\n";
}

TEST(SegmentsCsv, RoundTripsTheWriter) {
  PerformerOptions options;
  options.frames = 10;
  options.rate_hz = 100;
  SegmentFrames written = GeneratePerformer(options).true_segments;
  // Untracked samples, and a segment never tracked (it is left out, as the writer's input would).
  written.segments[4].tracked[6] = 0;
  written.segments[0].tracked[2] = 0;
  std::vector<double> times;
  const SegmentFrames read =
      ParseSegmentFramesCsv(SegmentFramesToCsv(written), "segments.csv", &times);
  EXPECT_EQ(read.source, "segments.csv");
  EXPECT_EQ(read.frame_count, 10);
  EXPECT_NEAR(read.rate_hz, 100.0, 1e-9);
  EXPECT_EQ(read.reference_frame, 0);
  ASSERT_EQ(times.size(), 10u);
  EXPECT_EQ(times[3], 0.03);
  ASSERT_EQ(read.segments.size(), written.segments.size());
  for (std::size_t s = 0; s < written.segments.size(); ++s) {
    const SegmentTrack& a = read.segments[s];
    const SegmentTrack& b = written.segments[s];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.tracked, b.tracked) << a.name;
    for (int f = 0; f < 10; ++f) {
      if (!b.tracked[f]) continue;
      // Position and rotation are written with 17 digits; the dual part is recomputed from
      // them: equal to a few ulps of a 1-2 m translation.
      EXPECT_TRUE(humsynth::testing::DqNear(a.pose[f], b.pose[f], 1e-15)) << a.name << " " << f;
    }
  }
}

TEST(SegmentsCsv, SubsetInAnyOrderAndTheReferenceFrame) {
  const std::string text = Header({"thorax", "pelvis"}) + "0,,,,,,,,0,0,1,1,0,0,0\n" +
                           "0.5,1,2,3,0,1,0,0,0,0,1,1,0,0,0\n";
  const SegmentFrames frames = ParseSegmentFramesCsv(text, "s.csv");
  ASSERT_EQ(frames.segments.size(), 2u);
  EXPECT_EQ(frames.segments[0].name, "pelvis");  // Segments() order, whatever the file's
  EXPECT_EQ(frames.segments[1].name, "thorax");
  EXPECT_EQ(frames.segments[1].tracked, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(frames.reference_frame, 1);  // the first frame with both tracked
  EXPECT_NEAR(frames.rate_hz, 2.0, 1e-12);
  EXPECT_EQ(frames.segments[1].pose[1].translation(), Eigen::Vector3d(1, 2, 3));
}

TEST(SegmentsCsv, WrongHeaderNamesTheColumn) {
  EXPECT_TRUE(ThrowsInputErrorWith([] { ParseSegmentFramesCsv("t,pelvis_x\n", "s.csv"); },
                                   {"s.csv: line 1, column 1", "expected 'time'", "got 't'"}));
  EXPECT_TRUE(ThrowsInputErrorWith(
      [] {
        ParseSegmentFramesCsv("time,tail_x,tail_y,tail_z,tail_qw,tail_qx,tail_qy,tail_qz\n",
                              "s.csv");
      },
      {"column 2", "a segment"}));
  EXPECT_TRUE(ThrowsInputErrorWith(
      [] {
        ParseSegmentFramesCsv("time,head_x,head_y,head_z,head_qx,head_qw,head_qy,head_qz\n",
                              "s.csv");
      },
      {"column 5", "expected 'head_qw'", "got 'head_qx'"}));
  EXPECT_TRUE(ThrowsInputErrorWith([] { ParseSegmentFramesCsv("time,head_x,head_y\n", "s.csv"); },
                                   {"seven columns"}));
  EXPECT_TRUE(ThrowsInputErrorWith(
      [] {
        ParseSegmentFramesCsv(Header({"head", "head"}), "s.csv");
      },
      {"column 9", "once"}));
}

TEST(SegmentsCsv, BadCellsNameLineAndColumn) {
  const std::string header = Header({"pelvis"});
  EXPECT_TRUE(
      ThrowsInputErrorWith([&] { ParseSegmentFramesCsv(header + "0,0,0,x1,1,0,0,0\n", "s.csv"); },
                           {"s.csv: line 2, column 4 (pelvis_z)", "'x1'"}));
  EXPECT_TRUE(
      ThrowsInputErrorWith([&] { ParseSegmentFramesCsv(header + "0,0,0,1,1,0,0\n", "s.csv"); },
                           {"line 2", "expected 8 cells", "got 7"}));
  EXPECT_TRUE(ThrowsInputErrorWith(
      [&] { ParseSegmentFramesCsv(header + "0,0,0,1,0.5,0.5,0,0\n", "s.csv"); },
      {"line 2, column 5 (pelvis_qw)", "unit quaternion"}));
  EXPECT_TRUE(
      ThrowsInputErrorWith([&] { ParseSegmentFramesCsv(header + "0,0,,1,1,0,0,0\n", "s.csv"); },
                           {"line 2, column 3 (pelvis_y)", "all seven or none"}));
  EXPECT_TRUE(ThrowsInputErrorWith(
      [&] { ParseSegmentFramesCsv(header + "1,0,0,1,1,0,0,0\n0,0,0,1,1,0,0,0\n", "s.csv"); },
      {"line 3, column 1 (time)", "does not increase"}));
}

}  // namespace
}  // namespace humsynth::synth
