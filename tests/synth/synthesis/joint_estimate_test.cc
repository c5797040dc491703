#include <gtest/gtest.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/synthesis/joint_estimate.h>
#include <humsynth/synth/synthetic/performer.h>
#include <humsynth/synth/analysis/skeleton_comparison.h>

#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

// 600 frames of a noise-free rom, generated once for the tests that share it.
const Performer& NoiseFreeRom() {
  static const Performer performer = [] {
    PerformerOptions options;
    options.motion = PerformerMotion::kRom;
    options.frames = 600;
    return GeneratePerformer(options);
  }();
  return performer;
}

TEST(JointEstimate, ExactOnNoiseFreeMotion) {
  const Performer& p = NoiseFreeRom();
  for (const SkeletonJoint& truth : p.truth.joints) {
    if (truth.type == JointType::kRigid) continue;
    const JointMotion motion = RelativeJointMotion(p.true_segments, truth.parent, truth.child);
    ASSERT_EQ(motion.relative.size(), 600u);
    const JointEstimate e = EstimateJoint(truth.name, truth.type, motion);
    // Exact data satisfy the linear equations exactly: what is left is rounding amplified by
    // the conditioning of 3x3 normal equations (motions of ~1 rad): ~1e-12 m.
    switch (truth.type) {
      case JointType::kSpherical:
        EXPECT_LE((e.joint.center - truth.center).norm(), 1e-9) << truth.name;
        EXPECT_GT(e.gimbal_margin_rad, 0.1) << truth.name;
        break;
      case JointType::kUniversal:
        EXPECT_LE((e.joint.center - truth.center).norm(), 1e-9) << truth.name;
        // The null vector of a 9x9 normal matrix: the conditioning (eigenvalue gap ~1e-2 of
        // the largest for ±0.4 rad of axial rotation) amplifies rounding to ~1e-12 rad.
        EXPECT_LE(AxisAngle(e.joint.axes[0], truth.axes[0]), 1e-9) << truth.name;
        EXPECT_LE(AxisAngle(e.joint.axes[1], truth.axes[1]), 1e-9) << truth.name;
        break;
      case JointType::kRevolute:
        EXPECT_LE(AxisAngle(e.joint.axes[0], truth.axes[0]), 1e-9) << truth.name;
        EXPECT_LE(LineDistance(truth.center, e.joint.center, e.joint.axes[0]), 1e-9) << truth.name;
        break;
      case JointType::kRigid:
        break;
    }
    // The angles reproduce the relative motions.
    e.joint.Validate(1e-9);
    const int dof = e.joint.Dof();
    for (std::size_t i = 0; i < motion.relative.size(); i += 37) {
      const DualQuaterniond model = e.joint.Displacement(&e.angles[i * dof]);
      EXPECT_LE(RotationError(model, motion.relative[i]), 1e-6) << truth.name << " sample " << i;
      EXPECT_LE(PositionError(model, motion.relative[i], truth.center), 1e-6) << truth.name;
    }
  }
}

TEST(JointEstimate, AStructureFromFewerSamplesStillGivesEverySamplesAnglesAndItsGimbalMargin) {
  const Performer& p = NoiseFreeRom();
  for (const SkeletonJoint& truth : p.truth.joints) {
    if (truth.type == JointType::kRigid) continue;
    const JointMotion motion = RelativeJointMotion(p.true_segments, truth.parent, truth.child);
    const JointEstimate all = EstimateJoint(truth.name, truth.type, motion);
    const JointEstimate few = EstimateJoint(truth.name, truth.type, motion, 50);
    // Exact data: 50 samples determine the structure as exactly as 600 do (rounding, as above).
    EXPECT_LE((few.joint.center - all.joint.center).norm(), 1e-9) << truth.name;
    ASSERT_EQ(few.angles.size(), all.angles.size());  // every sample's angles, not 50
    if (truth.type != JointType::kSpherical) {
      for (std::size_t k = 0; k < all.joint.axes.size(); ++k) {
        EXPECT_LE(AxisAngle(few.joint.axes[k], all.joint.axes[k]), 1e-9) << truth.name;
      }
      for (std::size_t i = 0; i < all.angles.size(); ++i) {
        ASSERT_NEAR(few.angles[i], all.angles[i], 1e-8) << truth.name << " entry " << i;
      }
      continue;
    }
    // An S triad is a free choice, taken from the samples' principal axes, so 50 samples may
    // choose another; its decomposition is still exact, and its margin is every sample's (90°
    // less the largest middle angle of all 600), not the 50's.
    double largest = 0.0;
    for (std::size_t i = 0; i < motion.relative.size(); ++i) {
      largest = std::max(largest, std::abs(few.angles[3 * i + 1]));
      const DualQuaterniond model = few.joint.Displacement(&few.angles[3 * i]);
      ASSERT_LE(RotationError(model, motion.relative[i]), 1e-9) << truth.name << " sample " << i;
    }
    EXPECT_NEAR(few.gimbal_margin_rad, M_PI / 2 - largest, 1e-12) << truth.name;
    EXPECT_GT(few.gimbal_margin_rad, 0.1) << truth.name;
  }
}

// Past 8,000 samples ChooseSphericalTriad looks at every other one; the margin reported must
// still be every sample's. Among small turns, one of 75° about the chosen triad's middle axis at
// an odd sample (which that stride skips) is the largest middle angle, so a margin of the strided
// samples alone would miss it.
TEST(JointEstimate, AnSJointsGimbalMarginIsEverySamplesPastTheTriadsStride) {
  const Eigen::Vector3d centre(0.1, -0.05, 0.2);
  const auto about_centre = [&](const Eigen::Vector3d& turn) {
    const Eigen::Quaterniond r(Eigen::AngleAxisd(turn.norm(), turn.normalized()));
    return DualQuaterniond::FromRotationTranslation(r, centre - r * centre);
  };
  JointMotion motion;
  for (int i = 0; i < 8001; ++i) {
    const double t = 0.01 * i;  // small turns about all three axes, ≤ 20°
    motion.relative.push_back(about_centre(Eigen::Vector3d(
        0.35 * std::sin(t), 0.3 * std::sin(1.7 * t + 1), 0.3 * std::cos(0.9 * t) + 0.05)));
    motion.frames.push_back(i);
  }
  constexpr std::size_t kSkipped = 4001;
  const Eigen::Vector3d middle_axis =
      EstimateJoint("hip", JointType::kSpherical, motion).joint.axes[1];
  motion.relative[kSkipped] = about_centre(middle_axis * (75 * M_PI / 180));
  const JointEstimate e = EstimateJoint("hip", JointType::kSpherical, motion);
  // The triad did not see that sample (it is the same), yet the margin must.
  ASSERT_LE(AxisAngle(e.joint.axes[1], middle_axis), 1e-12);
  double largest = 0.0, largest_seen = 0.0;
  for (std::size_t i = 0; i < motion.relative.size(); ++i) {
    const double middle = std::abs(std::remainder(e.angles[3 * i + 1], 2 * M_PI));
    largest = std::max(largest, middle);
    if (i != kSkipped) largest_seen = std::max(largest_seen, middle);
  }
  EXPECT_NEAR(largest, 75 * M_PI / 180, 1e-9);  // exact decomposition of a pure middle turn
  ASSERT_GT(largest, largest_seen + 0.5);
  // The margin is computed from those same angles: rounding only.
  EXPECT_NEAR(e.gimbal_margin_rad, M_PI / 2 - largest, 1e-12);
}

TEST(JointEstimate, AnglesAreContinuous) {
  PerformerOptions options;
  options.motion = PerformerMotion::kDance;
  options.frames = 600;
  const Performer p = GeneratePerformer(options);
  for (const SkeletonJoint& truth : p.truth.joints) {
    if (truth.type == JointType::kRigid) continue;
    const JointEstimate e = EstimateJoint(
        truth.name, truth.type, RelativeJointMotion(p.true_segments, truth.parent, truth.child));
    const int dof = e.joint.Dof();
    for (std::size_t i = 1; i < e.angles.size() / dof; ++i) {
      for (int k = 0; k < dof; ++k) {
        // At 120 Hz no joint turns 0.5 rad in one frame; a 2π jump would show here.
        ASSERT_LT(std::abs(e.angles[i * dof + k] - e.angles[(i - 1) * dof + k]), 0.5)
            << truth.name << " hinge " << k << " sample " << i;
      }
    }
  }
}

}  // namespace
}  // namespace humsynth::synth
