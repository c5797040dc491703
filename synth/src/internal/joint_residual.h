#pragma once

// One sample's residual of a joint's design equation, r = W·(J(θ)·K − X), with its derivatives
// in closed form: in the angles (for the per-sample inverse kinematics) and in the structure's
// ambient parameters (for Levenberg–Marquardt on the structure). The same function as the
// autodiffed residual functors of joint_synthesis.cc, parameter for parameter, so the two
// solvers there fit one model; written out by hand because the hand-written derivatives cost a
// small fraction of a Jet evaluation, and this is the synthesis' innermost loop.

#include <humsynth/synth/joint_models.h>

#include <array>

namespace humsynth::synth::internal {

/// The structure as joint_synthesis.cc parametrises it, in the fit's local coordinates.
/// Ambient parameters, in this order (the columns of the structure derivative):
///   S: centre (3) | offset (6)
///   T: centre (3), rotation (w, x, y, z) turning axes[0], axes[1] (4) | offset (6)
///   R: line point (3), line direction (3) | offset (6)
/// The offset K holds a turn (k[0], k[1], see OffsetTurn) and a translation k[3..5].
struct JointParameters {
  JointType type = JointType::kRigid;
  const double* centre = nullptr;    ///< S, T: centre; R: the line's point and direction (6)
  const double* rotation = nullptr;  ///< T only
  double offset[6] = {0, 0, 0, 0, 0, 0};
  std::array<Eigen::Vector3d, 3> axes;    ///< S: the fixed triad; T: the axes before `rotation`
  std::array<Eigen::Vector3d, 2> across;  ///< R: the basis of the offset's turn across the axis
  double dual_weight = 1.0;
};

/// Ambient structure parameters before the offset: 3, 7, 6 (S, T, R).
int StructureAmbientSize(JointType type);

constexpr int kMaxAmbient = 13;  ///< T's 7 + the offset's 6
using ResidualVector = Eigen::Matrix<double, 8, 1>;
using AngleJacobian = Eigen::Matrix<double, 8, 3>;  ///< the first dof columns are used
using StructureJacobian = Eigen::Matrix<double, 8, kMaxAmbient>;

/// Writes r; `d_theta` (when not null) gets dr/dθ, `d_structure` (when not null) dr/d(ambient)
/// in the layout of JointParameters (the offset's unused turn parameters get zero columns).
void EvaluateJointResidual(const JointParameters& parameters, const ResidualVector& data,
                           const double* theta, ResidualVector* r, AngleJacobian* d_theta,
                           StructureJacobian* d_structure);

/// The angles that minimise |r| with the structure held: Gauss–Newton from `theta` (updated in
/// place), a prediction of the solution, so one or two steps suffice. Returns false when a step
/// is not finite (theta is then left at the last finite value). When `r` is not null it gets the
/// residual at the returned angles, with `d_theta` and `d_structure` (when not null) evaluated at
/// the last step's start: a step that ends the solve is below 1e-7 rad, so the residual is
/// carried across it to first order (error ~1e-14) and the derivatives are 1e-7 stale, which
/// Levenberg–Marquardt does not notice. `near`: `theta` is a first-order prediction, so the
/// first step is likely the last.
bool SolveSampleAngles(const JointParameters& parameters, const ResidualVector& data, double* theta,
                       ResidualVector* r = nullptr, AngleJacobian* d_theta = nullptr,
                       StructureJacobian* d_structure = nullptr, bool near = false);

}  // namespace humsynth::synth::internal
