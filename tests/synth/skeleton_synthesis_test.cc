#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/error_metric.h>
#include <humsynth/synth/input_error.h>
#include <humsynth/synth/joint_ik.h>
#include <humsynth/synth/performer.h>
#include <humsynth/synth/segment_fit.h>
#include <humsynth/synth/skeleton_synthesis.h>

#include <cmath>
#include <sstream>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;

TEST(SynthesizeSkeleton, WholeNoiseFreePerformer) {
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 300;
  const Performer p = GeneratePerformer(options);
  const SynthesisResult r = SynthesizeSkeleton(p.true_segments);
  ASSERT_EQ(r.skeleton.joints.size(), 14u);
  EXPECT_EQ(r.skeleton.dof(), 27);
  EXPECT_EQ(r.skeleton.segments.size(), 15u);
  EXPECT_EQ(r.trajectory.hinges, p.truth.hingeNames());  // MJCF order, DESIGN.md names
  EXPECT_EQ(r.trajectory.frameCount(), 300);
  for (const SkeletonJoint& joint : r.skeleton.joints) {
    const SkeletonJoint* truth = p.truth.find(joint.name);
    ASSERT_NE(truth, nullptr);
    EXPECT_EQ(joint.type, truth->type);
    if (joint.type == JointType::kSpherical || joint.type == JointType::kUniversal) {
      EXPECT_LE((joint.center - truth->center).norm(), 1e-4) << joint.name;  // issue: 0.1 mm
    }
    EXPECT_EQ(joint.frames_used, 300);
    EXPECT_LE(joint.error->rotation_rad.max, 1e-6) << joint.name;
  }
  // The root is the captured pelvis frame.
  EXPECT_LE(PositionError(r.trajectory.root[123], p.true_segments.find("pelvis")->pose[123]),
            1e-12);
}

TEST(SynthesizeSkeleton, PartialCaptureGivesThePartItCovers) {
  PerformerOptions options;
  options.frames = 120;
  const Performer p = GeneratePerformer(options);
  SegmentFrames frames = p.true_segments;
  // An upper-body capture without the legs, and a right forearm lost entirely.
  std::vector<SegmentTrack> kept;
  for (SegmentTrack& t : frames.segments) {
    if (t.name.find("thigh") == std::string::npos && t.name.find("shank") == std::string::npos &&
        t.name.find("foot") == std::string::npos && t.name != "forearm_r") {
      kept.push_back(t);
    }
  }
  frames.segments = kept;
  const SynthesisResult r = SynthesizeSkeleton(frames);
  std::vector<std::string> names;
  for (const SkeletonJoint& j : r.skeleton.joints) names.push_back(j.name);
  EXPECT_THAT(names, ::testing::ElementsAre("lumbar", "neck", "shoulder_l", "elbow_l", "wrist_l",
                                            "shoulder_r"));
  std::string all;
  for (const std::string& m : r.messages) all += m + "\n";
  EXPECT_THAT(all, HasSubstr("elbow_r: left out, forearm_r is not tracked"));
  EXPECT_THAT(all,
              HasSubstr("wrist_r: left out, its parent segment forearm_r is not in the skeleton"));
  EXPECT_THAT(all, HasSubstr("hip_l: left out, thigh_l is not tracked"));
}

TEST(SynthesizeSkeleton, GapsAreInterpolatedAndSaidSo) {
  PerformerOptions options;
  options.frames = 100;
  const Performer p = GeneratePerformer(options);
  SegmentFrames frames = p.true_segments;
  for (SegmentTrack& t : frames.segments) {
    if (t.name != "hand_l") continue;
    for (int f = 40; f < 50; ++f) t.tracked[f] = 0;
  }
  const SynthesisResult r = SynthesizeSkeleton(frames);
  std::string all;
  for (const std::string& m : r.messages) all += m + "\n";
  EXPECT_THAT(all,
              HasSubstr("wrist_l: 10 frames without both segments tracked: angles interpolated"));
  const int column = static_cast<int>(
      std::find(r.trajectory.hinges.begin(), r.trajectory.hinges.end(), "wrist_l") -
      r.trajectory.hinges.begin());
  // Linear between frames 39 and 50: the midpoint value lies between its neighbours' values.
  const double a = r.trajectory.angle(39, column), b = r.trajectory.angle(50, column);
  EXPECT_NEAR(r.trajectory.angle(45, column), a + (b - a) * 6.0 / 11.0, 1e-12);
}

TEST(SynthesizeSkeleton, TopologyFileSetsJointTypes) {
  const Topology t = ParseTopology(
      R"({"format": "humsynth.topology/1", "joints": {"lumbar": "S", "shoulder_l": "T"}})",
      "t.json");
  PerformerOptions options;
  options.frames = 200;
  options.motion = PerformerMotion::kRom;
  const Performer p = GeneratePerformer(options);
  SynthesisOptions so;
  so.topology = t;
  const SynthesisResult r = SynthesizeSkeleton(p.true_segments, so);
  EXPECT_EQ(r.skeleton.find("lumbar")->type, JointType::kSpherical);
  EXPECT_EQ(r.skeleton.find("shoulder_l")->type, JointType::kUniversal);
  EXPECT_EQ(r.skeleton.dof(), 27 + 3 - 1);
  // A universal joint cannot follow a spherical motion: its error is far above the S joint's.
  EXPECT_GT(r.skeleton.find("shoulder_l")->error->rotation_rad.rms,
            100 * r.skeleton.find("shoulder_r")->error->rotation_rad.rms + 1e-3);
  EXPECT_THROW(
      ParseTopology(R"({"format": "humsynth.topology/1", "joints": {"tail": "S"}})", "t.json"),
      InputError);
  EXPECT_THROW(
      ParseTopology(R"({"format": "humsynth.topology/1", "joints": {"neck": "ball"}})", "t.json"),
      InputError);
}

TEST(SynthesizeSkeleton, FrameSelectionAndRepeatsStayExactOnExactData) {
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 600;
  const Performer p = GeneratePerformer(options);
  struct Case {
    const char* selection;
    int max_frames;
    int repeats;
  };
  for (const Case c : {Case{"even", 60, 1}, Case{"informative", 40, 1}, Case{"all", 0, 3}}) {
    SCOPED_TRACE(c.selection + std::string(" repeats ") + std::to_string(c.repeats));
    SynthesisOptions so;
    so.frame_selection = c.selection;
    so.max_frames = c.max_frames;
    so.repeats = c.repeats;
    const SynthesisResult r = SynthesizeSkeleton(p.true_segments, so);
    for (const SkeletonJoint& joint : r.skeleton.joints) {
      const SkeletonJoint* truth = p.truth.find(joint.name);
      if (joint.type == JointType::kSpherical || joint.type == JointType::kUniversal) {
        EXPECT_LE((joint.center - truth->center).norm(), 1e-6) << joint.name;
      }
      if (c.max_frames > 0) {
        EXPECT_EQ(joint.frames_used, c.max_frames) << joint.name;
      }
      // Every frame's angles, fitted or not, reproduce the motion (inverse kinematics).
      EXPECT_LE(joint.error->rotation_rad.max, 1e-6) << joint.name;
      EXPECT_LE(joint.error->position_m.max, 1e-6) << joint.name;
    }
    if (c.repeats > 1) {
      std::string all;
      for (const std::string& m : r.messages) all += m + "\n";
      EXPECT_THAT(all, HasSubstr("hip_l: 3 repeated syntheses averaged"));
    }
  }
}

TEST(SolveJointAngles, ReproducesTheFitsOwnAngles) {
  // At the solution of the joint fit each frame's angles are optimal for the structure, so
  // inverse kinematics on that structure must land on the same angles (to the solver's
  // convergence, ~1e-9 rad here).
  PerformerOptions options;
  options.motion = PerformerMotion::kDance;
  options.frames = 300;
  options.noise_mm = 1.0;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames frames = FitSegmentFrames(p.markers, p.marker_set);
  for (const char* name : {"shoulder_l", "knee_r", "wrist_l"}) {
    const SkeletonJoint& truth = *p.truth.find(name);
    const JointMotion motion = RelativeJointMotion(frames, truth.parent, truth.child);
    const JointSolution s =
        SolveJoint(name, truth.type, motion, EstimateJoint(name, truth.type, motion));
    const Eigen::Vector3d o = 0.5 * (motion.parent_origin + motion.child_origin);
    const int dof = s.joint.dof();
    std::vector<double> angles(dof);
    for (std::size_t i = 0; i < motion.relative.size(); i += 7) {
      SolveJointAngles(s.joint, motion.relative[i], &s.angles[i * dof], angles.data(), {}, o);
      for (int k = 0; k < dof; ++k) {
        ASSERT_NEAR(angles[k], s.angles[i * dof + k], 1e-6) << name << " sample " << i;
      }
    }
  }
}

TEST(SynthesisOptions, AreValidated) {
  SynthesisOptions so;
  so.frame_selection = "best";
  EXPECT_THROW(so.Validate(), InputError);
  so.frame_selection = "even";
  so.max_frames = 2;
  EXPECT_THROW(so.Validate(), InputError);
  so.max_frames = 10;
  so.repeats = 0;
  EXPECT_THROW(so.Validate(), InputError);
}

TEST(SegmentFramesCsv, HasTheDesignedColumnsAndEmptyCells) {
  PerformerOptions options;
  options.frames = 3;
  SegmentFrames frames = GeneratePerformer(options).true_segments;
  frames.segments.pop_back();  // foot_r untracked everywhere
  std::istringstream csv(SegmentFramesToCsv(frames));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_THAT(header, ::testing::StartsWith("time,pelvis_x,pelvis_y,pelvis_z,pelvis_qw,pelvis_qx,"
                                            "pelvis_qy,pelvis_qz,thorax_x"));
  EXPECT_THAT(header, ::testing::EndsWith("foot_r_qz"));
  EXPECT_THAT(row, ::testing::EndsWith(",,,,,,,"));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 15 * 7);
}

TEST(SynthesizeSkeleton, NeedsThePelvis) {
  PerformerOptions options;
  options.frames = 10;
  SegmentFrames frames = GeneratePerformer(options).true_segments;
  frames.segments.erase(frames.segments.begin());
  EXPECT_THROW(SynthesizeSkeleton(frames), InputError);
}

}  // namespace
}  // namespace humsynth::synth
