#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/analysis/skeleton_comparison.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/io/segments_csv.h>
#include <humsynth/synth/io/topology_file.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/model/topology.h>
#include <humsynth/synth/synthesis/joint_ik.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>

#include <cmath>
#include <map>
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
  // The performer's truth is in the paper's topology (its trunk rigid): synthesized in the same,
  // every joint meets its true one.
  SynthesisOptions paper;
  paper.topology = PaperTopology();
  const SynthesisResult r = SynthesizeSkeleton(p.true_segments, paper);
  ASSERT_EQ(r.skeleton.joints.size(), 14u);
  EXPECT_EQ(r.skeleton.Dof(), 27);
  EXPECT_EQ(r.skeleton.segments.size(), 15u);
  EXPECT_EQ(r.trajectory.hinges, p.truth.HingeNames());  // MJCF order, docs/file-formats.md names
  EXPECT_EQ(r.trajectory.FrameCount(), 300);
  for (const SkeletonJoint& joint : r.skeleton.joints) {
    const SkeletonJoint* truth = p.truth.find(joint.name);
    ASSERT_NE(truth, nullptr);
    EXPECT_EQ(joint.type, truth->type);
    if (joint.type == JointType::kSpherical || joint.type == JointType::kUniversal) {
      EXPECT_LE((joint.center - truth->center).norm(), 1e-4) << joint.name;  // bound: 0.1 mm
    }
    EXPECT_EQ(joint.frames_used, 300);
    EXPECT_LE(joint.error->rotation_rad.max, 1e-6) << joint.name;
  }
  // The root is the captured pelvis frame.
  EXPECT_LE(PositionError(r.trajectory.root[123], p.true_segments.find("pelvis")->pose[123]),
            1e-12);
}

// The lumbar angles of every frame, from the trajectory (the lumbar's hinges come first).
std::vector<Eigen::Vector3d> LumbarAngles(const SynthesisResult& r) {
  EXPECT_EQ(r.trajectory.hinges[0], "lumbar_1");
  std::vector<Eigen::Vector3d> out;
  for (int f = 0; f < r.trajectory.FrameCount(); ++f) {
    out.emplace_back(r.trajectory.Angle(f, 0), r.trajectory.Angle(f, 1), r.trajectory.Angle(f, 2));
  }
  return out;
}

TEST(SynthesizeSkeleton, DefaultFreesTheLumbarAndFindsTheRigidTrunkStill) {
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 300;
  const Performer p = GeneratePerformer(options);
  ASSERT_EQ(p.truth.find("lumbar")->type, JointType::kRigid);
  const SynthesisResult r = SynthesizeSkeleton(p.true_segments);
  ASSERT_EQ(r.skeleton.joints.size(), 14u);
  EXPECT_EQ(r.skeleton.Dof(), 30);  // the paper's 27 and the lumbar's 3
  std::vector<std::string> hinges = {"lumbar_1", "lumbar_2", "lumbar_3"};
  for (const std::string& h : p.truth.HingeNames()) hinges.push_back(h);
  EXPECT_EQ(r.trajectory.hinges, hinges);
  const SkeletonJoint& lumbar = *r.skeleton.find("lumbar");
  EXPECT_EQ(lumbar.type, JointType::kSpherical);
  // Exact data and a trunk that never bends: every angle is zero, to the 1e-6 rad the exact fits
  // of this file reach, and the joint says its motion determines nothing.
  for (const Eigen::Vector3d& theta : LumbarAngles(r)) EXPECT_LE(theta.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE(lumbar.error->rotation_rad.max, 1e-6);
  EXPECT_THAT(lumbar.observability, ::testing::Contains(HasSubstr("barely moved: lumbar")));
  // The other joints are fitted from their own segments' motion: as in the paper's topology.
  SynthesisOptions paper;
  paper.topology = PaperTopology();
  const SynthesisResult q = SynthesizeSkeleton(p.true_segments, paper);
  for (const SkeletonJoint& joint : q.skeleton.joints) {
    if (joint.name == "lumbar") continue;
    EXPECT_LE((r.skeleton.find(joint.name)->center - joint.center).norm(), 1e-9) << joint.name;
  }
  // No true structure to compare the S with: CompareToTruth leaves it out.
  for (const JointDeviation& d :
       CompareToTruth(r.skeleton, p.true_segments, p.truth, p.true_segments))
    EXPECT_NE(d.joint, "lumbar");
}

TEST(SynthesizeSkeleton, RigidTrunkUnderMarkerNoiseGivesLumbarAnglesAtTheNoiseLevel) {
  // 1 mm noise turns a 4-marker cluster's frame by ~0.3–0.6° about each axis, the pelvis' and the
  // thorax's independently, and every angle is measured from the reference frame's own noisy
  // frames: seeds 1–8 of walk, rom and dance measure 0.37–0.92° rms on the worst lumbar hinge.
  // 1.5° rms leaves room, and stays below the 3° rms at which a rigid joint's segments count as
  // turning (ObservabilityThresholds::rigid_motion_rad).
  PerformerOptions options;
  options.frames = 600;
  options.noise_mm = 1.0;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames frames = FitSegmentFrames(p.markers, p.marker_set);
  const std::vector<Eigen::Vector3d> angles = LumbarAngles(SynthesizeSkeleton(frames));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& theta : angles) sum += theta.cwiseAbs2();
  const Eigen::Vector3d rms = (sum / static_cast<double>(angles.size())).cwiseSqrt();
  EXPECT_LE(rms.maxCoeff(), 1.5 * M_PI / 180) << rms.transpose() * 180 / M_PI << " deg";
}

TEST(SynthesizeSkeleton, DefaultLumbarFollowsATrunkThatTurns) {
  // The thorax twisted by up to 12° about the vertical through its origin (8.5° rms, a trunk in
  // gait): the default S lumbar takes the twist, exactly on exact data, where the paper's rigid
  // one cannot.
  PerformerOptions options;
  options.frames = 240;
  SegmentFrames frames = GeneratePerformer(options).true_segments;
  ASSERT_EQ(frames.reference_frame, 0);  // where the twist is zero
  std::vector<double> twist(frames.frame_count);
  SegmentTrack& thorax = *std::find_if(frames.segments.begin(), frames.segments.end(),
                                       [](const SegmentTrack& t) { return t.name == "thorax"; });
  for (std::size_t i = 0; i < thorax.pose.size(); ++i) {
    twist[i] = 12.0 * M_PI / 180 * std::sin(2.0 * M_PI * static_cast<double>(i) / 120.0);
    const Eigen::Vector3d origin = thorax.pose[i].translation();
    thorax.pose[i] = DualQuaterniond::FromTranslation(origin) *
                     DualQuaterniond::FromRotationTranslation(
                         Eigen::Quaterniond(Eigen::AngleAxisd(twist[i], Eigen::Vector3d::UnitZ())),
                         Eigen::Vector3d::Zero()) *
                     DualQuaterniond::FromTranslation(-origin) * thorax.pose[i];
  }
  const SynthesisResult r = SynthesizeSkeleton(frames);
  const SkeletonJoint& lumbar = *r.skeleton.find("lumbar");
  EXPECT_LE(lumbar.error->rotation_rad.max, 1e-6);
  EXPECT_LE(lumbar.error->position_m.max, 1e-6);
  // The lumbar's turn in every frame is the twist's (a rotation's angle is the same in every frame
  // it is seen from), to the exact fits' 1e-6 rad.
  const std::vector<Eigen::Vector3d> angles = LumbarAngles(r);
  double sum = 0.0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const Eigen::Quaterniond turn = lumbar.joint().Displacement(angles[i].data()).rotation();
    const double angle = 2 * std::atan2(turn.vec().norm(), std::abs(turn.w()));
    EXPECT_NEAR(angle, std::abs(twist[i]), 1e-6) << "frame " << i;
    sum += angle * angle;
  }
  // Two whole periods of the sine: its rms is exactly amplitude / √2.
  EXPECT_NEAR(std::sqrt(sum / angles.size()), 12.0 / std::sqrt(2.0) * M_PI / 180, 1e-6);
  SynthesisOptions paper;
  paper.topology = PaperTopology();
  EXPECT_GT(SynthesizeSkeleton(frames, paper).skeleton.find("lumbar")->error->rotation_rad.rms,
            8.0 * M_PI / 180);
}

WorstDeviations WorstOf(const SynthesisResult& found, const SegmentFrames& frames,
                        const Performer& p) {
  const WorstDeviations w = Worst(CompareToTruth(found.skeleton, frames, p.truth, p.true_segments));
  EXPECT_EQ(w.segment_unknown, 0);  // every segment is tracked at the reference
  return w;
}

TEST(SynthesizeSkeleton, NoisyRangeOfMotionMeetsTheAccuracyBounds) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // 1 mm marker noise, 1,200 frames of rom. The accuracy bounds: S centres within 3 mm (in the
  // world at the reference configuration, as it asks), R and T axes within 1°, here in the
  // segment each axis is fixed to (CompareToTruth). In the world at the reference an axis also
  // carries that one frame's own noise, which no number of frames averages down: ~1 mm /
  // (4 cm·√4) ≈ 0.7° about a limb's long axis for a 4-marker cluster, measured 0.2–1.17° over
  // seeds 1–8 (README, "The reference frame's own noise"), so there it gets 1.5° (~2σ). In the
  // segment frames seeds 1–8 measure (bench/reference_noise_study) T 0.10–0.27°, R 0.08–0.26°.
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 1200;
  options.noise_mm = 1.0;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames frames = FitSegmentFrames(p.markers, p.marker_set);
  // The per-joint synthesis' model against the paper's, both before refinement on the markers
  // (skeleton_refinement_test.cc), which takes either to the same bundle optimum.
  SynthesisOptions per_joint;
  per_joint.refine = false;
  const WorstDeviations ours = WorstOf(SynthesizeSkeleton(frames, per_joint), frames, p);
  constexpr double kDegree = M_PI / 180;
  EXPECT_LE(ours.s_centre_m, 3e-3);
  EXPECT_LE(ours.t_segment_rad, 1.0 * kDegree);
  EXPECT_LE(ours.r_segment_rad, 1.0 * kDegree);
  EXPECT_LE(ours.t_world_rad, 1.5 * kDegree);
  EXPECT_LE(ours.r_world_rad, 1.5 * kDegree);
  // The paper's model on the same frames: the reference frame's noise bends its structure.
  SynthesisOptions paper = per_joint;
  paper.joint.child_offset = false;
  const WorstDeviations theirs = WorstOf(SynthesizeSkeleton(frames, paper), frames, p);
  EXPECT_GT(theirs.t_world_rad, ours.t_world_rad);
  EXPECT_GT(theirs.r_world_rad, ours.r_world_rad);
}

TEST(SynthesizeSkeleton, BeatsTheClosedFormEstimatesOnNoisyDataWithSoftTissueArtefact) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // The fit must do better than the closed-form centre-of-rotation / axis-of-rotation estimates it
  // starts from (EstimateJoint), on noisy data with soft-tissue artefact: 1 mm noise and
  // markers sliding 5 mm per radian of their segment's proximal joint. Both in the world at the
  // reference configuration. One number per joint: metres of centre error (for R the distance
  // of the true centre from the axis line) plus, for hinges, 0.1 m per radian of axis error (a
  // segment's half length turns a tilt into that much displacement at its end).
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 600;
  options.noise_mm = 1.0;
  options.sta_mm_per_rad = 5.0;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames frames = FitSegmentFrames(p.markers, p.marker_set);
  const SynthesisResult fitted = SynthesizeSkeleton(frames);
  double closed_sum = 0.0, fitted_sum = 0.0;
  int better = 0, compared = 0;
  for (const SkeletonJoint& joint : fitted.skeleton.joints) {
    const SkeletonJoint& truth = *p.truth.find(joint.name);
    if (truth.type == JointType::kRigid) continue;
    auto error = [&](const Eigen::Vector3d& centre, const std::vector<Eigen::Vector3d>& axes) {
      double e = truth.type == JointType::kRevolute ? LineDistance(truth.center, centre, axes[0])
                                                    : (centre - truth.center).norm();
      for (std::size_t k = 0; k < axes.size() && truth.type != JointType::kSpherical; ++k) {
        e += 0.1 * AxisAngle(axes[k], truth.axes[k]);
      }
      return e;
    };
    const JointMotion motion = RelativeJointMotion(frames, truth.parent, truth.child);
    const JointEstimate start = EstimateJoint(truth.name, truth.type, motion);
    const double closed = error(start.joint.center, start.joint.axes);
    const double ours = error(joint.center, joint.axes);
    closed_sum += closed;
    fitted_sum += ours;
    better += ours < closed;
    ++compared;
  }
  // Measured: 132 against 375 mm over the 13 joints; every T joint 3-8x closer. Not every joint:
  // the artefact drags the S centres, where the closed form's centre of rotation is as good or
  // better (3 of the 4 S joints here, by 1-2 mm).
  EXPECT_LT(fitted_sum, 0.5 * closed_sum);  // at least twice as close over the skeleton
  EXPECT_GE(better, compared - 4);
}

TEST(SynthesizeSkeleton, FrameSitesAndAnglesReproduceFramesSeenThroughAReferenceError) {
  // Exact motion seen as if each segment's reference pose were off by its own small error E_s
  // (P_s = D_s·E_s in every frame but the reference itself, the shape of reference-frame noise).
  // The model's bodies (the joints chained from the pelvis) times the frame sites must give
  // every other frame back exactly: the offsets K carry E down the tree, the angles absorb the
  // rest. Exact to the solver's convergence (~1e-9).
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 200;
  const Performer p = GeneratePerformer(options);
  SegmentFrames frames = p.true_segments;
  const int ref = frames.reference_frame;
  testing::Sampler sampler(7);
  for (SegmentTrack& track : frames.segments) {
    if (track.name == "pelvis" || track.name == "thorax") continue;  // the rigid trunk: exact
    const DualQuaterniond origin = track.pose[ref];
    const DualQuaterniond error =
        origin *
        DualQuaterniond::FromRotationTranslation(
            Eigen::Quaterniond(Eigen::AngleAxisd(0.02, sampler.UnitVector())),
            0.003 * sampler.UnitVector()) *
        origin.inverse();
    for (int f = 0; f < frames.frame_count; ++f) {
      if (f != ref) track.pose[f] = track.pose[f] * origin.inverse() * error * origin;
    }
  }
  const SynthesisResult r = SynthesizeSkeleton(frames);
  ASSERT_EQ(r.skeleton.frame_sites.size(), 15u);
  for (int f : {1, 70, 199}) {
    std::map<std::string, DualQuaterniond> body{{"pelvis", DualQuaterniond::Identity()}};
    const DualQuaterniond root =
        frames.find("pelvis")->pose[f] * frames.find("pelvis")->pose[ref].inverse();
    std::size_t column = 0;
    for (const SkeletonJoint& joint : r.skeleton.joints) {
      std::vector<double> angles;
      for (int k = 0; k < joint.joint().Dof(); ++k) {
        angles.push_back(r.trajectory.Angle(f, static_cast<int>(column++)));
      }
      body[joint.child] = body.at(joint.parent) * joint.joint().Displacement(angles.data());
    }
    for (const SegmentTrack& track : frames.segments) {
      SCOPED_TRACE(track.name + " frame " + std::to_string(f));
      const DualQuaterniond model =
          root * body.at(track.name) * r.skeleton.frame_sites.at(track.name);
      EXPECT_LE(PositionError(model, track.pose[f]), 1e-8);
      EXPECT_LE(RotationError(model, track.pose[f]), 1e-8);
    }
  }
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
  const double a = r.trajectory.Angle(39, column), b = r.trajectory.Angle(50, column);
  EXPECT_NEAR(r.trajectory.Angle(45, column), a + (b - a) * 6.0 / 11.0, 1e-12);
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
  EXPECT_EQ(r.skeleton.Dof(), 27 + 3 - 1);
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
    FrameSelection selection;
    int max_frames;
    int repeats;
  };
  for (const Case c :
       {Case{FrameSelection::kEven, 60, 1}, Case{FrameSelection::kInformative, 40, 1},
        Case{FrameSelection::kAll, 0, 3}}) {
    SCOPED_TRACE(std::string(FrameSelectionName(c.selection)) + " repeats " +
                 std::to_string(c.repeats));
    SynthesisOptions so;
    so.topology = PaperTopology();  // the performer's own: every joint has a true centre to meet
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
    const int dof = s.joint.Dof();
    std::vector<double> angles(dof);
    JointIkOptions ik;
    ik.offset = s.child_offset;
    for (std::size_t i = 0; i < motion.relative.size(); i += 7) {
      SolveJointAngles(s.joint, motion.relative[i], &s.angles[i * dof], angles.data(), ik, o);
      for (int k = 0; k < dof; ++k) {
        ASSERT_NEAR(angles[k], s.angles[i * dof + k], 1e-6) << name << " sample " << i;
      }
    }
  }
}

TEST(FrameSelection, NamesParseBackAndAWrongWordGetsTheCommandLinesMessage) {
  for (const FrameSelection selection :
       {FrameSelection::kAll, FrameSelection::kEven, FrameSelection::kInformative}) {
    EXPECT_EQ(ParseFrameSelection(FrameSelectionName(selection), "--frames-used"), selection);
  }
  EXPECT_EQ(FrameSelectionName(SynthesisOptions{}.frame_selection), "all");
  EXPECT_EQ(FrameSelectionName(FrameSelection::kInformative), "informative");
  try {
    ParseFrameSelection("best", "--frames-used");
    ADD_FAILURE() << "'best' was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--frames-used must be all, even or informative, got 'best'");
  }
}

TEST(SynthesisOptions, AreValidated) {
  SynthesisOptions so;
  // The frame selection is a FrameSelection: a word outside all, even and informative is refused
  // where it is read.
  EXPECT_THROW(ParseFrameSelection("best", "--frames-used"), InputError);
  so.frame_selection = FrameSelection::kEven;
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
