#include <gtest/gtest.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/analysis/skeleton_comparison.h>

#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

constexpr double kDeg = M_PI / 180.0;

JointSolution Solve(const SkeletonJoint& truth, const SegmentFrames& frames,
                    const JointSynthesisOptions& options = {}) {
  const JointMotion motion = RelativeJointMotion(frames, truth.parent, truth.child);
  return SolveJoint(truth.name, truth.type, motion, EstimateJoint(truth.name, truth.type, motion),
                    options);
}

// knee_l of a noise-free 300-frame rom: its truth and its exact relative motion.
struct ExactKnee {
  Performer performer;
  SkeletonJoint truth;
  JointMotion motion;
};

ExactKnee MakeExactKnee() {
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 300;
  ExactKnee knee{GeneratePerformer(options), {}, {}};
  knee.truth = *knee.performer.truth.find("knee_l");
  knee.motion =
      RelativeJointMotion(knee.performer.true_segments, knee.truth.parent, knee.truth.child);
  return knee;
}

// A constant error of a child's pose: a turn by `angle` about `axis` through `pivot`, then
// `shift`.
DualQuaterniond PoseError(const Eigen::Vector3d& pivot, const Eigen::Vector3d& shift, double angle,
                          const Eigen::Vector3d& axis) {
  return DualQuaterniond::FromTranslation(pivot + shift) *
         DualQuaterniond::FromRotation(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis))) *
         DualQuaterniond::FromTranslation(-pivot);
}

TEST(SolveJoint, NoiseFreeMotionGivesTheTruth) {
  // The accuracy bounds: S and T centres within 0.1 mm, axes within 0.01°, angles within 1e-6 rad.
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 400;
  const Performer p = GeneratePerformer(options);
  for (const SkeletonJoint& truth : p.truth.joints) {
    if (truth.type == JointType::kRigid) continue;
    SCOPED_TRACE(truth.name);
    const JointSolution s = Solve(truth, p.true_segments);
    EXPECT_TRUE(s.report.converged) << s.report.message;
    if (truth.type == JointType::kRevolute) {
      EXPECT_LE(LineDistance(truth.center, s.joint.center, s.joint.axes[0]), 1e-4);
    } else {
      EXPECT_LE((s.joint.center - truth.center).norm(), 1e-4);
    }
    if (truth.type != JointType::kSpherical) {
      for (std::size_t k = 0; k < truth.axes.size(); ++k) {
        EXPECT_LE(AxisAngle(s.joint.axes[k], truth.axes[k]), 0.01 * kDeg) << "axis " << k;
      }
    }
    // Angles: the model reproduces every frame's true relative motion (for S the triad is a free
    // choice, so compare motions, not numbers), and R/T angles equal the truth up to axis sign.
    const int dof = s.joint.Dof();
    const auto& hinges = p.truth_trajectory.hinges;
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      const int f = s.frames[i];
      if (truth.type != JointType::kSpherical) {
        for (int k = 0; k < dof; ++k) {
          const std::string hinge = truth.joint().HingeNames()[k];
          const int column =
              static_cast<int>(std::find(hinges.begin(), hinges.end(), hinge) - hinges.begin());
          const double sign = s.joint.axes[k].dot(truth.axes[k]) < 0 ? -1.0 : 1.0;
          ASSERT_NEAR(sign * s.angles[i * dof + k], p.truth_trajectory.Angle(f, column), 1e-6)
              << hinge << " frame " << f;
        }
      }
    }
    EXPECT_LE(s.errors.rotation_rad.max, 1e-6);
    EXPECT_LE(s.errors.position_m.max, 1e-6);
  }
}

TEST(SolveJoint, ChildOffsetAbsorbsAConstantReferenceError) {
  // Exact motions seen through a constant error of the child's reference pose, X = J(θ)·E:
  // the paper's model must bend its structure to explain E, the offset model fits it exactly
  // (to the solver's tolerance) and keeps the structure. E is 1° and 2 mm, the size of one
  // frame's pose noise on a small cluster.
  ExactKnee knee = MakeExactKnee();
  const SkeletonJoint& truth = knee.truth;
  JointMotion& motion = knee.motion;
  const DualQuaterniond error = PoseError(motion.child_origin, Eigen::Vector3d(0.002, 0.0, 0.0),
                                          kDeg, Eigen::Vector3d(0.6, 0.0, 0.8));
  for (DualQuaterniond& x : motion.relative) x = x * error;
  const JointEstimate start = EstimateJoint(truth.name, truth.type, motion);
  JointSynthesisOptions paper;
  paper.child_offset = false;
  const JointSolution bent = SolveJoint(truth.name, truth.type, motion, start, paper);
  const JointSolution kept = SolveJoint(truth.name, truth.type, motion, start);
  EXPECT_GT(bent.errors.position_m.rms, 1e-4);  // the error shows as misfit, 0.1 mm or more
  EXPECT_LE(kept.errors.position_m.max, 1e-8);
  EXPECT_LE(kept.errors.rotation_rad.max, 1e-8);
  // The turn of E about g1 × g2 is in K; its turns about g1 and g2 look like other angles, which
  // turn g2 about g1 by at most E's 1°.
  EXPECT_LE(AxisAngle(kept.joint.axes[0], truth.axes[0]), 1e-6);
  EXPECT_LE(AxisAngle(kept.joint.axes[1], truth.axes[1]), 1.0 * kDeg + 1e-6);
}

TEST(SolveJoint, RobustLossKeepsBadFramesFromDraggingTheStructure) {
  // A knee (T) seen exactly, except that every tenth frame's child pose is off by 10° about an
  // axis across the first hinge and 3 cm (a marker swap, a bad cluster fit). Those samples'
  // residuals are ~0.02–0.09 in the paper's metric against ~0 for the rest. Unweighted, they drag
  // the structure; Cauchy with its scale at 0.003 weighs them by ρ' = 1/(1 + |r|²/0.003²) ≤ 2 %,
  // so what is left of the drag is at most a tenth of the unweighted one. Both solvers take the
  // loss and agree.
  ExactKnee knee = MakeExactKnee();
  const SkeletonJoint& truth = knee.truth;
  JointMotion& motion = knee.motion;
  const DualQuaterniond bad = PoseError(motion.child_origin, Eigen::Vector3d(0.03, 0.0, 0.0),
                                        10 * kDeg, truth.axes[0].unitOrthogonal());
  for (std::size_t i = 5; i < motion.relative.size(); i += 10) {
    motion.relative[i] = motion.relative[i] * bad;
  }
  const JointEstimate start = EstimateJoint(truth.name, truth.type, motion);
  auto axis_error = [&](const JointSolution& s) {
    return std::max(AxisAngle(s.joint.axes[0], truth.axes[0]),
                    AxisAngle(s.joint.axes[1], truth.axes[1]));
  };
  auto centre_error = [&](const JointSolution& s) {
    return (s.joint.center - truth.center).norm();
  };
  JointSynthesisOptions plain;
  JointSynthesisOptions robust;
  robust.loss = RobustLoss::kCauchy;
  robust.loss_scale = 0.003;
  const JointSolution dragged = SolveJoint(truth.name, truth.type, motion, start, plain);
  const JointSolution kept = SolveJoint(truth.name, truth.type, motion, start, robust);
  robust.solver = JointSolver::kBlocks;
  const JointSolution kept_blocks = SolveJoint(truth.name, truth.type, motion, start, robust);
  ASSERT_TRUE(kept.report.converged) << kept.report.message;
  EXPECT_GT(axis_error(dragged), 0.05 * kDeg);  // the drag is there to be removed
  EXPECT_LE(axis_error(kept), 0.1 * axis_error(dragged));
  EXPECT_LE(centre_error(kept), 0.1 * centre_error(dragged) + 1e-5);
  EXPECT_NEAR(kept.report.final_cost, kept_blocks.report.final_cost,
              1e-6 * kept_blocks.report.final_cost);
  EXPECT_LE(AxisAngle(kept.joint.axes[0], kept_blocks.joint.axes[0]), 1e-3 * kDeg);
}

TEST(SolveJoint, ProjectedAndBlockSolversReachOneOptimum) {
  // Two solvers of one cost: the paper's shape (per-frame angle blocks, autodiff, Schur) and
  // variable projection (closed-form derivatives). The block solver stops once a step moved the
  // structure by under 0.1σ, after which Gauss–Newton (at a rate of the residuals' size, ≲1e-2)
  // leaves ~1e-3σ to go; the projected one also stops where its next Gauss–Newton step would be
  // under 0.1σ, which leaves that step, 0.1σ, to go (good to the same rate). So they must agree
  // within 0.12σ of the uncertainty they report (their σ's include the reference frame's noise,
  // so they are at least the white-noise σ of the stop). Their costs lie above the optimum by
  // ½δᵀHδ = (δ/σ)²·cost/ν for ν residuals less unknowns, so with δ ≤ 0.1σ (and the rate) they
  // agree within 0.012/ν of the cost.
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
#if defined(__SANITIZE_ADDRESS__)
  options.frames = 120;  // the same paths; the block solver's autodiff is slow sanitized
#else
  options.frames = 600;
#endif
  options.noise_mm = 1.0;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames frames = FitSegmentFrames(p.markers, p.marker_set);
  JointSynthesisOptions blocks;
  blocks.solver = JointSolver::kBlocks;
  for (const SkeletonJoint& truth : p.truth.joints) {
    if (truth.type == JointType::kRigid) continue;
    SCOPED_TRACE(truth.name);
    const JointSolution fast = Solve(truth, frames);
    const JointSolution paper = Solve(truth, frames, blocks);
    ASSERT_TRUE(fast.report.converged) << fast.report.message;
    ASSERT_TRUE(paper.report.converged) << paper.report.message;
    const JointUncertainty& u = paper.uncertainty;
    if (truth.type == JointType::kRevolute) {
      EXPECT_LE(LineDistance(fast.joint.center, paper.joint.center, paper.joint.axes[0]),
                0.12 * u.line_m);
    } else {
      EXPECT_LE((fast.joint.center - paper.joint.center).norm(), 0.12 * u.centre_m);
    }
    for (std::size_t k = 0; k < u.axes_rad.size(); ++k) {
      EXPECT_LE(AxisAngle(fast.joint.axes[k], paper.joint.axes[k]), 0.12 * u.axes_rad[k]);
    }
    const double nu = (8.0 - truth.joint().Dof()) * static_cast<double>(fast.frames.size());
    EXPECT_NEAR(fast.report.final_cost, paper.report.final_cost,
                0.012 / nu * paper.report.final_cost);
    // The same formula at (nearly) the same point: the σ's agree to their own rounding.
    EXPECT_NEAR(fast.uncertainty.centre_m, u.centre_m, 1e-3 * u.centre_m);
    EXPECT_NEAR(fast.uncertainty.line_m, u.line_m, 1e-3 * u.line_m);
  }
}

}  // namespace
}  // namespace humsynth::synth
