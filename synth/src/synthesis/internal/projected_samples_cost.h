#pragma once

// Variable projection for one joint's design equations: a Ceres cost function over a run of
// samples that sees only the structure's parameter blocks. Each sample's angles are solved
// inside (the angles that fit it best for the structure asked about), and the Jacobian handed
// to Ceres is the structure's with those angles' share projected out, (I − Jθ·Jθ⁺)·J_s: exactly
// what eliminating one angle block per sample by the Schur complement leaves, computed in
// fixed-size arithmetic per sample instead of Ceres' general block machinery.

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "synthesis/internal/joint_residual.h"

namespace humsynth::synth::internal {

/// What the cost functions of one joint share. `angles` are the warm starts, updated by every
/// evaluation (so Ceres must evaluate on one thread); sample i's angles start at
/// angles[angle_offset[i]].
struct ProjectedSamples {
  JointParameters fixed;  ///< type, axes, across, dual weight; the pointers are set per call
  std::vector<ResidualVector> data;
  std::vector<std::size_t> angle_offset;
  double* angles = nullptr;
};

/// The structure's parameter blocks, in the order SolveJoint adds them: S: centre (3),
/// offset (3); T: centre (3), rotation (4), offset (4); R: line (6), offset (5). The offset
/// block holds only the parameters of JointParameters::offset the type uses (OffsetParameters),
/// so it needs no manifold.
std::vector<int> StructureBlockSizes(JointType type);

/// Which of JointParameters::offset's six the offset block holds, in order.
std::vector<int> OffsetParameters(JointType type);

/// The blocks' values one after another, and back.
std::vector<double> Flatten(double const* const* blocks, const std::vector<int>& sizes);
void Unflatten(const std::vector<double>& flat, const std::vector<int>& sizes,
               double* const* blocks);

/// Points `parameters` at Ceres' blocks (in StructureBlockSizes order) and copies the offset.
void BindParameters(const double* const* blocks, JointParameters* parameters);

class ProjectedSamplesCost final : public ceres::CostFunction {
 public:
  /// Samples [begin, end) of `samples` (not owned; must outlive the cost function).
  /// `compressed`: hand Ceres the samples' Gauss–Newton information (JᵀJ, Jᵀr, |r|²) as a
  /// square root of parameters + 1 rows instead of 8 rows a sample. Levenberg–Marquardt's steps,
  /// costs and convergence tests are the same; Ceres' work per sample is gone. Not with a robust
  /// loss, which must see each sample's residual (give each sample its own uncompressed block).
  ProjectedSamplesCost(ProjectedSamples* samples, std::size_t begin, std::size_t end,
                       bool compressed);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  /// Brings the samples' angles to the structure `parameters` (after the solve, whose last
  /// evaluation may have been a step Ceres rejected, or after a step taken without Ceres),
  /// starting from their first-order prediction, and gives the samples' |r|² there. No
  /// derivatives of the structure: a third of an evaluation. False if a sample's solve fails.
  bool SolveAnglesAt(double const* const* parameters, double* squares = nullptr) const;

  /// Moves every sample's angles to their first-order prediction at `parameters` from the last
  /// evaluation; those the prediction moves by more than `solve_past` radians are then solved
  /// (angles only, from the prediction). What the prediction leaves is second order in the move
  /// plus ~1 % of it (the Gauss–Newton response leaves out r·∂²r): ~1e-6 rad past a move of
  /// 1e-4. Gives how many samples were solved; −1 if there was no evaluation to predict from
  /// (the angles untouched) or a sample's solve failed.
  /// (A hinge's angle has no first-order response to its axis tilting, so for a large step
  /// the second-order term is not bounded by the move: the caller keeps steps small.)
  int PredictAnglesAt(double const* const* parameters, double solve_past) const;

  /// Forgets the last evaluation, so that the next one starts every sample's angles where they
  /// are (another cost over the same samples has moved them).
  void Forget() const;

  /// The compressed Gauss–Newton information of the last evaluation, R (parameters + 1 rows
  /// × parameters, RᵀR = JᵀJ) and r̃ (Rᵀr̃ = Jᵀr, |r̃|² = |r|²), if it was at `parameters`;
  /// false if not, or if this cost is not compressed.
  bool LastInformationAt(double const* const* parameters, Eigen::MatrixXd* root,
                         Eigen::VectorXd* residual) const;

 private:
  // Solves every sample's angles at `now`, sums their |r|² into `squares` and writes the
  // residuals and the projected Jacobian (8·samples × used), or with `compressed_` their
  // square-root information. Null `residuals` and `jacobian`: the angles and |r|² only.
  bool EvaluateSamples(const std::vector<double>& now, double* residuals, double* jacobian,
                       double* squares) const;

  void KeepAngles(std::vector<double>* angles) const;
  void RestoreAngles(const std::vector<double>& angles) const;

  ProjectedSamples* samples_;
  std::size_t begin_, end_;
  bool compressed_;
  int used_ = 0;  ///< ambient parameters, all blocks
  // Levenberg–Marquardt evaluates a candidate, then, once it is accepted, asks for the Jacobian
  // at that same point; so every evaluation computes both and keeps them for that second call.
  mutable std::vector<double> last_;            ///< the parameters of the last evaluation
  mutable std::vector<double> last_residuals_;  ///< its residuals and Jacobian (row-major,
  mutable std::vector<double> last_jacobian_;   ///< residuals × used)
  mutable double last_squares_ = 0.0;           ///< and the samples' |r|²
  // dθ/d(parameters) of each sample at `last_` (dof × used, column-major), so the next
  // evaluation starts each sample's angles at their first-order prediction and Gauss–Newton
  // has only second-order error left to remove: one step instead of two or three.
  mutable std::vector<double> sensitivity_;
  mutable std::vector<double> kept_;         ///< the evaluation before the last one
  mutable std::vector<double> kept_angles_;  ///< and the samples' angles there
  mutable double kept_squares_ = 0.0;        ///< and |r|²
};

}  // namespace humsynth::synth::internal
