#pragma once

// The pseudo-inverse of a joint's Gauss–Newton information, which both the projected solver's
// last step (gauss_newton_step.h) and the uncertainty at the solution (joint_uncertainty.h) take:
// a structure direction the motion does not determine has no information and gets none back.

#include <Eigen/Core>

namespace humsynth::synth::internal {

// Eigenvalues below this fraction of the largest are numerically null: a symmetric JᵀJ summed over
// thousands of samples carries rounding of about machine epsilon times its largest eigenvalue, so
// 1e-10 leaves six orders of margin while keeping genuinely weak (but present) information.
constexpr double kRankTolerance = 1e-10;

/// Pseudo-inverse of a symmetric positive semi-definite matrix; `null_count` gets how many
/// eigenvalues fell below the rank threshold.
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& a, int* null_count = nullptr);

}  // namespace humsynth::synth::internal
