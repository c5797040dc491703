#pragma once

// The uncertainty of a fitted joint's structure (JointUncertainty): the covariance of its tangent
// step with every sample's angles eliminated, from the residuals' per-frame noise, which averages
// down over the samples, and from the reference poses' noise, which is in every sample alike and
// does not. Both solvers of joint_synthesis.cc hand it the same residual at the solution.

#include <ceres/loss_function.h>
#include <humsynth/synth/model/skeleton.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "synthesis/internal/joint_residual.h"

namespace humsynth::synth::internal {

/// One fitted sample: its angles and its relative motion as fitted (local coordinates, signed).
struct SampleBlock {
  double* theta;
  DualQuaterniond data;
};

/// How a tangent step moves the structure's ambient parameters (those of StructureJacobian).
struct StructureBlocks {
  Eigen::MatrixXd tangent;  ///< ambient × tangent: d(ambient)/d(step) at the solution
  int nuisance = 0;         ///< trailing tangent parameters to eliminate (the child's offset)
};

/// The tangent map at the solution: T's `rotation` (w, x, y, z) and R's `line` (point, direction)
/// as the fit left them; with `child_offset` the offset's six parameters follow, to be
/// eliminated, and without it the offset (a constant block) has no columns.
StructureBlocks StructureAtSolution(JointType type, const double* rotation, const double* line,
                                    bool child_offset);

/// The covariance of the structure's tangent step with the angles eliminated (JointUncertainty).
/// `at_solution`: the structure both solvers' residuals run on, prepared at the solution (its
/// derivative columns are the ambient parameters in StructureBlocks order). `all_squares`: Σ|r|²
/// over every sample at the solution, or negative if not known.
JointUncertainty MeasureUncertainty(JointType type, const StructureBlocks& structure,
                                    const std::vector<SampleBlock>& samples,
                                    const PreparedJoint& at_solution,
                                    const ceres::LossFunction* loss,
                                    const std::array<Eigen::Vector3d, 2>& axes_world,
                                    const Eigen::Vector3d& p_parent, const Eigen::Vector3d& p_child,
                                    double dual_weight, double all_squares);

}  // namespace humsynth::synth::internal
