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

/// What of the residual depends on the structure alone, worked out once for all samples: the
/// hinge axes, the offset K and how the structure's parameters turn it.
struct PreparedJoint {
  JointType type = JointType::kRigid;
  double dual_weight = 1.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< S, T: the centre; R: the line's point
  /// S: the triad; T: g1, g2, g1 × g2; R: the direction.
  std::array<Eigen::Vector3d, 3> axes = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                         Eigen::Vector3d::Zero()};
  Eigen::Matrix<double, 3, 4> dg1 = Eigen::Matrix<double, 3, 4>::Zero();  ///< T: ∂g1/∂rotation
  Eigen::Matrix<double, 3, 4> dg2 = Eigen::Matrix<double, 3, 4>::Zero();  ///< T: ∂g2/∂rotation
  Eigen::Quaterniond kq = Eigen::Quaterniond::Identity();                 ///< K's real part
  Eigen::Quaterniond kd{0, 0, 0, 0};                                      ///< K's dual part
  Eigen::Quaterniond half_t{0, 0, 0, 0};                                  ///< ½(0, t)
  std::array<Eigen::Quaterniond, 3> translation_kd;  ///< ∂kd/∂t_i = ½(0, e_i)·kq
  /// An ambient parameter that turns K: its column, ∂kq and ½(0, t)·∂kq.
  struct Turn {
    int column = 0;
    Eigen::Quaterniond dq{0, 0, 0, 0};
    Eigen::Quaterniond half_t_dq{0, 0, 0, 0};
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
/// ~1e-10) and the derivatives are ~1e-5 stale, which Levenberg–Marquardt does not notice. `near`:
/// `theta` is a first-order prediction, so the first step is likely the last.
bool SolveSampleAngles(const PreparedJoint& parameters, const ResidualVector& data, double* theta,
                       ResidualVector* r = nullptr, AngleJacobian* d_theta = nullptr,
                       StructureJacobian* d_structure = nullptr, bool near = false);

}  // namespace humsynth::synth::internal
