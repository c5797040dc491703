// Every motion capture in ../shared/mocap becomes segment frames with the marker set humsynth
// chooses for it by itself, covering the segments its markers cover.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/capture/bvh.h>
#include <humsynth/synth/capture/capture_reader.h>
#include <humsynth/synth/capture/marker_set.h>
#include <humsynth/synth/framing/segment_fit.h>

#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;

struct SharedCapture {
  const char* file;
  const char* marker_set;
  std::vector<std::string> segments;  // tracked in at least 90 % of the frames
  std::vector<std::string> absent;    // never tracked
  // Real marker clusters are not rigid (skin, wands, labelling): the mean fit residual per segment
  // stays within this. 15 mm is far above a good capture's 1–5 mm and far below the residual of a
  // marker assigned to the wrong segment (tens of millimetres).
  double max_mean_residual_m = 0.015;
};

const std::vector<std::string> kAll = {"pelvis",    "thorax",  "head",        "upper_arm_l",
                                       "forearm_l", "hand_l",  "upper_arm_r", "forearm_r",
                                       "hand_r",    "thigh_l", "shank_l",     "foot_l",
                                       "thigh_r",   "shank_r", "foot_r"};

std::vector<SharedCapture> Captures() {
  return {
      {"pig_walk_pycgm/Movement_trial.c3d",
       "plug-in-gait",
       kAll,
       {},
       0.02},  // thigh_r wand wobbles
      {"qualisys_gait/Qualisys.c3d", "qualisys-gait", kAll, {}},
      {"func_hip_knee_qtm/right_knee.c3d", "qtm-functional", kAll, {}},
      {"shoulder_arm_vicon/Vicon.c3d",
       "vicon-shoulder-arm",
       {"pelvis", "thorax", "upper_arm_r", "forearm_r", "hand_r"},
       {"head", "upper_arm_l", "thigh_l"}},
      {"cmu_01_01_jumps/01_01.c3d", "cmu", kAll, {}, 0.02},  // LUPA slides on the skin (16 mm)
      {"cmu_85_02_jumptwist/85_02.c3d", "cmu", kAll, {}},
      {"hdm05_mm_walk_floor/HDM_mm_01-02_03_120.c3d", "cmu", kAll, {}, 0.02},
      {"ballet_trc_motek/ballet_reduced.trc", "cmu", kAll, {}},
      {"opensim_gait2354_trc/subject01_walk1.trc",
       "opensim-gait2354",
       {"pelvis", "thorax", "head", "upper_arm_l", "forearm_l", "upper_arm_r", "forearm_r",
        "thigh_l", "shank_l", "foot_l", "thigh_r", "shank_r", "foot_r"},
       {"hand_l", "hand_r"}},
  };
}

TEST(SharedSegmentFrames, EveryMotionCaptureIsTracked) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const auto dir = humsynth::testing::SharedDir() / "mocap";
  for (const SharedCapture& expected : Captures()) {
    SCOPED_TRACE(expected.file);
    const MarkerCapture capture = ReadMarkerCapture((dir / expected.file).string());
    const MarkerSet set = ChooseMarkerSet("", capture);
    EXPECT_EQ(set.name, expected.marker_set);
    const SegmentFrames frames = FitSegmentFrames(capture, set);
    for (const std::string& name : expected.segments) {
      const SegmentTrack* track = frames.find(name);
      ASSERT_NE(track, nullptr) << name;
      EXPECT_GE(track->TrackedCount(), 0.9 * frames.frame_count) << name;
      double sum = 0;
      for (int f = 0; f < frames.frame_count; ++f) {
        if (track->tracked[f]) sum += track->residual_m[f];
      }
      EXPECT_LT(sum / track->TrackedCount(), expected.max_mean_residual_m) << name;
      // World-aligned at the reference (docs/file-formats.md).
      EXPECT_EQ(track->pose[frames.reference_frame].rotation().vec().norm(), 0.0) << name;
    }
    for (const std::string& name : expected.absent) EXPECT_EQ(frames.find(name), nullptr) << name;
    // Z is up in the world whatever the file's convention: the thorax sits 0.15–0.7 m above the
    // pelvis (seated or standing), the pelvis 0.5–1.2 m above a foot when the feet are tracked.
    const int ref = frames.reference_frame;
    const auto z = [&](const char* name) { return frames.find(name)->pose[ref].translation().z(); };
    EXPECT_GT(z("thorax") - z("pelvis"), 0.15);
    EXPECT_LT(z("thorax") - z("pelvis"), 0.7);
    if (frames.find("foot_l")) {
      EXPECT_GT(z("pelvis") - z("foot_l"), 0.5);
      EXPECT_LT(z("pelvis") - z("foot_l"), 1.2);
    }
  }
}

TEST(SharedSegmentFrames, PlugInGaitThighsAreCompletedWithTheHipCentre) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const auto path = humsynth::testing::SharedDir() / "mocap/cmu_01_01_jumps/01_01.c3d";
  const MarkerCapture capture = ReadMarkerCapture(path.string());
  const SegmentFrames frames = FitSegmentFrames(capture, CmuMarkerSet());
  std::string all;
  for (const std::string& m : frames.messages) all += m + "\n";
  EXPECT_THAT(all, HasSubstr("thigh_l: only 2 markers (LTHI, LKNE): completed with the hip_l"));
  EXPECT_THAT(all, HasSubstr("thigh_r: only 2 markers (RTHI, RKNE): completed with the hip_r"));
}

TEST(SharedSegmentFrames, LowerBodyPlugInGaitIsRecognised) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const auto path = humsynth::testing::SharedDir() / "mocap/vicon_ws_dec_int_pig/PlugInC3D.c3d";
  const MarkerCapture capture = ReadMarkerCapture(path.string());
  const MarkerSet set = ChooseMarkerSet("", capture);
  EXPECT_EQ(set.name, "plug-in-gait");
  const SegmentFrames frames = FitSegmentFrames(capture, set);
  for (const char* name :
       {"pelvis", "thigh_l", "shank_l", "foot_l", "thigh_r", "shank_r", "foot_r"}) {
    EXPECT_NE(frames.find(name), nullptr) << name;  // 43 % of samples missing: tracked in part
  }
  EXPECT_EQ(frames.find("head"), nullptr);
  int modeled = 0;
  for (PointType t : capture.types) modeled += t == PointType::kModeled;
  EXPECT_EQ(modeled, 36);  // PELO … RTOL: Plug-in Gait's segment points, never markers
  EXPECT_GE(capture.MarkerIndex("RCLA"), 0);  // a clavicle marker here, not a segment point
}

TEST(SharedSegmentFrames, PlugInGaitOutputsAndSegmentPointsAreNotMarkers) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const auto path = humsynth::testing::SharedDir() / "mocap/pig_walk_pycgm/Movement_trial.c3d";
  const MarkerCapture capture = ReadMarkerCapture(path.string());
  int labelled = 0, unlabelled = 0, modeled = 0;
  for (int i = 0; i < capture.PointCount(); ++i) {
    if (capture.types[i] == PointType::kModeled) ++modeled;
    if (capture.types[i] != PointType::kMarker) continue;
    (capture.labels[i].front() == '*' ? unlabelled : labelled)++;
  }
  EXPECT_EQ(labelled, 39);    // the Plug-in Gait full-body markers (README)
  EXPECT_EQ(unlabelled, 42);  // *115 … *156
  EXPECT_EQ(modeled, 78);     // 19 segments × (O, A, L, P) + CentreOfMass, CentreOfMassFloor
  EXPECT_LT(capture.MarkerIndex("PELO"), 0);
  EXPECT_LT(capture.MarkerIndex("LKneeAngles"), 0);
}

TEST(SharedSegmentFrames, CmuBvhGivesEverySegment) {
  HUMSYNTH_REQUIRE_SHARED_MOCAP();
  const auto path = humsynth::testing::SharedDir() / "mocap/cmu_bvh_131/131_03.bvh";
  const SegmentFrames frames = SegmentFramesFromBvh(ReadBvh(path.string()), CmuBvhMapping(), 'y');
  EXPECT_EQ(frames.segments.size(), 15u);
}

}  // namespace
}  // namespace humsynth::synth
