#pragma once

// One sample's residual of a joint's design equation, r = W·(J(θ)·K − X), with its derivatives
// in closed form: in the angles (for the per-sample inverse kinematics) and in the structure's
// ambient parameters (for Levenberg–Marquardt on the structure). Both solvers of
// joint_synthesis.cc run on it (the block-shaped one through sample_block_cost.h), so they fit
// one model; written out by hand because the hand-written derivatives cost a small fraction of
// a Jet evaluation (the block solver took 1.4× as long with automatic differentiation), and
// this is the synthesis' innermost loop. Tested against the public joint model and against
// central differences (tests/synth/joint_residual_test.cc).

#include <humsynth/synth/model/joint_models.h>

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

/// What of the residual depends on the structure alone, worked out once for all samples. The
/// hinges' rotation is r(θ) = (β_w, β_1·a_1 + β_2·a_2 + β_3·a_3) for the axes a_k and hinge
/// coefficients β(θ) (closed forms of joint_models.h), and J = (r, (0, p × r_v)) is linear in r,
/// as is M = J·K in J, so W·M = model·β: one 8 × 4 matrix per structure leaves a sample a few
/// sines and one small product. The derivatives are linear maps of r the same way.
struct PreparedJoint {
  JointType type = JointType::kRigid;
  double dual_weight = 1.0;
  /// S: the triad; T: g1, g2, g1 × g2; R: the direction (columns; the rest zero).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 4> dg1 = Eigen::Matrix<double, 3, 4>::Zero();  ///< T: ∂g1/∂rotation
  Eigen::Matrix<double, 3, 4> dg2 = Eigen::Matrix<double, 3, 4>::Zero();  ///< T: ∂g2/∂rotation
  using Map = Eigen::Matrix<double, 8, 4>;
  Map model = Map::Zero();  ///< β (w, 1, 2, 3) ↦ W·M
  Map of_r = Map::Zero();   ///< r (w, x, y, z) ↦ W·M
  /// ∂(W·M)/∂p = point_move·[r_v]×ᵀ in the dual rows: the centre (or line point) moves J's dual
  /// part by (0, δp × r_v).
  Eigen::Matrix<double, 4, 3> point_move = Eigen::Matrix<double, 4, 3>::Zero();
  /// ∂(W·M)/∂t_i = translation.block<4, 4>(4i, 0)·r in the dual rows (K's translation).
  Eigen::Matrix<double, 12, 4> translation = Eigen::Matrix<double, 12, 4>::Zero();
  /// An ambient parameter that turns K: its column, and r ↦ ∂(W·M)/∂(parameter).
  struct Turn {
    int column = 0;
    Map of_r = Map::Zero();
  };
  std::array<Turn, 5> turns;  ///< T: 4 rotation parameters + k0; R: 3 direction + k0, k1
  int turn_count = 0;
};

PreparedJoint PrepareJoint(const JointParameters& parameters);

/// Writes r; `d_theta` (when not null) gets dr/dθ, `d_structure` (when not null) dr/d(ambient)
/// in the layout of JointParameters (the offset's unused turn parameters get zero columns).
void EvaluateJointResidual(const PreparedJoint& parameters, const ResidualVector& data,
                           const double* theta, ResidualVector* r, AngleJacobian* d_theta,
                           StructureJacobian* d_structure);

/// The angles that minimise |r| with the structure held: Gauss–Newton from `theta` (updated in
/// place), a prediction of the solution, so one or two steps suffice. Returns false when a step
/// is not finite (theta is then left at the last finite value). When `r` is not null it gets the
/// residual at the returned angles, with `d_theta` and `d_structure` (when not null) evaluated at
/// the last step's start: a step that ends the solve is below 1e-5 rad (or leaves, by the
/// observed rate, under 1e-10), so the residual is carried across it to first order (error
/// ~1e-10) and the derivatives are ~1e-5 stale, which Levenberg–Marquardt does not notice.
bool SolveSampleAngles(const PreparedJoint& parameters, const ResidualVector& data, double* theta,
                       ResidualVector* r = nullptr, AngleJacobian* d_theta = nullptr,
                       StructureJacobian* d_structure = nullptr);

}  // namespace humsynth::synth::internal
