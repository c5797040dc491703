#pragma once

/// Inverse kinematics of one joint with its structure known: the angles that bring J(θ) closest
/// to a relative motion X in the paper's metric, for frames the
/// structure was not fitted to.

#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/joint_models.h>

namespace humsynth::synth {

struct JointIkOptions {
  double dual_weight = 1.0;  ///< the weight of the dual (translation) part, as in the fit
  int iterations = 8;        ///< Gauss–Newton steps after the closed-form start
  /// The fit's child offset K (JointSolution::child_offset): the model is J(θ)·K.
  DualQuaterniond offset = DualQuaterniond::Identity();
};

/// Writes joint.Dof() angles to `angles`, starting from the closed-form decomposition of X's
/// rotation (EstimateAngles) and refining by Gauss–Newton on the 8-component residual; `previous`
/// (may be null) picks the 2π branch nearest the previous frame's angles so series stay
/// continuous. `point` is the origin the motion is expressed about (a point near the joint keeps
/// the metric independent of the laboratory origin).
void SolveJointAngles(const Joint& joint, const DualQuaterniond& relative, const double* previous,
                      double* angles, const JointIkOptions& options = {},
                      const Eigen::Vector3d& point = Eigen::Vector3d::Zero());

}  // namespace humsynth::synth
