#include <gtest/gtest.h>
#include <humsynth/synth/analysis/skeleton_comparison.h>

#include <cmath>
#include <stdexcept>

namespace humsynth::synth {
namespace {

constexpr double kDegree = M_PI / 180;

Eigen::Quaterniond Turn(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kDegree, axis.normalized()));
}

// An arm's elbow (R) and wrist (T) with exact segment frames over 10 frames, world-aligned at the
// reference (frame 0), as the generator's truth is.
struct Arm {
  Skeleton truth;
  SegmentFrames frames;
};

Arm TrueArm() {
  Arm arm;
  auto joint = [](const char* name, JointType type, const char* parent, const char* child,
                  const Eigen::Vector3d& centre, std::vector<Eigen::Vector3d> axes) {
    SkeletonJoint j;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.child = child;
    j.center = centre;
    j.axes = std::move(axes);
    return j;
  };
  arm.truth.joints.push_back(joint("elbow_l", JointType::kRevolute, "upper_arm_l", "forearm_l",
                                   {0.2, 0.1, 1.1}, {Eigen::Vector3d::UnitY()}));
  arm.truth.joints.push_back(joint("wrist_l", JointType::kUniversal, "forearm_l", "hand_l",
                                   {0.45, 0.1, 1.1},
                                   {Eigen::Vector3d(0, 0.6, 0.8), Eigen::Vector3d::UnitX()}));
  arm.frames.frame_count = 10;
  const char* names[] = {"upper_arm_l", "forearm_l", "hand_l"};
  for (int s = 0; s < 3; ++s) {
    SegmentTrack track;
    track.name = names[s];
    for (int f = 0; f < arm.frames.frame_count; ++f) {
      const Eigen::Quaterniond q = Turn(9.0 * f * (s + 1), Eigen::Vector3d(1, s, 2));
      track.pose.push_back(DualQuaterniond::FromRotationTranslation(q, {0.1 * s, 0.01 * f, 1}));
    }
    track.tracked.assign(arm.frames.frame_count, 1);
    arm.truth.frame_sites[track.name] = track.pose[0];
    arm.frames.segments.push_back(track);
  }
  return arm;
}

// What synthesis finds for it: every found segment frame sits a constant turn D off the true
// one (its definition comes from the reference frame's noisy markers) with zero-mean per-frame
// noise on top, and the reference configuration is off by a further turn C per segment (the
// reference frame's noise that no number of frames removes). The structure itself is exact in
// the found segment frames unless `tilt_deg` turns the axes there.
Arm FoundArm(const Arm& truth, double tilt_deg) {
  Arm found = truth;
  const Eigen::Quaterniond d = Turn(2.0, Eigen::Vector3d(1, 1, 0));
  for (SegmentTrack& track : found.frames.segments) {
    for (std::size_t f = 0; f < track.pose.size(); ++f) {
      const Eigen::Quaterniond noise = Turn(f % 2 ? 0.5 : -0.5, Eigen::Vector3d(0, 1, 1));
      track.pose[f] = track.pose[f] * DualQuaterniond::FromRotation(d * noise);
    }
    const Eigen::Quaterniond c = Turn(1.0, Eigen::Vector3d(3, -1, 1));
    found.truth.frame_sites[track.name] =
        truth.truth.frame_sites.at(track.name) * DualQuaterniond::FromRotation(d * c);
  }
  for (SkeletonJoint& joint : found.truth.joints) {
    for (std::size_t k = 0; k < joint.axes.size(); ++k) {
      const std::string& segment = k == 1 ? joint.child : joint.parent;
      const Eigen::Quaterniond site = found.truth.frame_sites.at(segment).rotation();
      const Eigen::Quaterniond true_site = truth.truth.frame_sites.at(segment).rotation();
      // The true axis in the found segment frame, tilted there across itself by tilt_deg.
      const Eigen::Vector3d local = d.conjugate() * (true_site.conjugate() * joint.axes[k]);
      joint.axes[k] = site * (Turn(tilt_deg, local.unitOrthogonal()) * local);
    }
  }
  return found;
}

TEST(CompareToTruth, ATruthAgainstItselfDeviatesNowhere) {
  const Arm arm = TrueArm();
  const std::vector<JointDeviation> d =
      CompareToTruth(arm.truth, arm.frames, arm.truth, arm.frames);
  ASSERT_EQ(d.size(), 2u);
  for (const JointDeviation& joint : d) {
    EXPECT_EQ(joint.centre_m, 0.0);
    for (double a : joint.axes_world_rad) EXPECT_LE(a, 1e-12);
    for (double a : joint.axes_segment_rad) EXPECT_LE(a, 1e-12);
  }
}

TEST(CompareToTruth, TheReferenceFramesNoiseShowsInTheWorldAndNotInTheSegment) {
  const Arm truth = TrueArm();
  const Arm found = FoundArm(truth, 0.0);
  for (const JointDeviation& joint :
       CompareToTruth(found.truth, found.frames, truth.truth, truth.frames)) {
    ASSERT_EQ(joint.axes_world_rad.size(), joint.type == JointType::kRevolute ? 1u : 2u);
    for (std::size_t k = 0; k < joint.axes_world_rad.size(); ++k) {
      // C's 1° turn shows in the world (in part: its component along an axis leaves that axis)
      // and not at all in the segment, where D and the ±0.5° noise are aligned away exactly
      // (the chordal mean of D·N and D·N⁻¹ is D).
      EXPECT_GT(joint.axes_world_rad[k], 0.3 * kDegree) << joint.joint << " axis " << k;
      EXPECT_LE(joint.axes_world_rad[k], 1.0 * kDegree + 1e-12) << joint.joint << " axis " << k;
      EXPECT_LE(joint.axes_segment_rad[k], 1e-12) << joint.joint << " axis " << k;
    }
  }
}

TEST(CompareToTruth, AnAxisTiltedInItsSegmentShowsAsThatTilt) {
  const Arm truth = TrueArm();
  const Arm found = FoundArm(truth, 0.5);
  for (const JointDeviation& joint :
       CompareToTruth(found.truth, found.frames, truth.truth, truth.frames)) {
    for (double a : joint.axes_segment_rad) EXPECT_NEAR(a, 0.5 * kDegree, 1e-12) << joint.joint;
  }
}

TEST(CompareToTruth, AHingeCentreCountsOnlyAcrossItsAxis) {
  const Arm truth = TrueArm();
  Arm found = truth;
  SkeletonJoint& elbow = found.truth.joints[0];
  const Eigen::Vector3d across = elbow.axes[0].unitOrthogonal();
  elbow.center += 0.03 * elbow.axes[0] + 0.002 * across;  // 3 cm along, 2 mm across
  EXPECT_NEAR(CompareToTruth(found.truth, found.frames, truth.truth, truth.frames)[0].centre_m,
              0.002, 1e-12);
}

TEST(CompareToTruth, ASegmentUntrackedAtTheReferenceGivesNoSegmentAngle) {
  const Arm truth = TrueArm();
  Arm found = truth;
  found.truth.frame_sites.erase("hand_l");  // synthesis leaves sites out where untracked
  const std::vector<JointDeviation> d =
      CompareToTruth(found.truth, found.frames, truth.truth, truth.frames);
  EXPECT_LE(d[1].axes_segment_rad[0], 1e-12);         // g1 is in the forearm
  EXPECT_TRUE(std::isnan(d[1].axes_segment_rad[1]));  // g2 is in the hand
}

TEST(CompareToTruth, SkeletonsOfDifferentReferencesAreRefused) {
  const Arm truth = TrueArm();
  Arm found = truth;
  found.truth.reference_frame = 3;
  EXPECT_THROW(CompareToTruth(found.truth, found.frames, truth.truth, truth.frames),
               std::invalid_argument);
}

}  // namespace
}  // namespace humsynth::synth
