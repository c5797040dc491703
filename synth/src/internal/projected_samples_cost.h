#pragma once

// Variable projection for one joint's design equations: a Ceres cost function over a run of
// samples that sees only the structure's parameter blocks. Each sample's angles are solved
// inside (the angles that fit it best for the structure asked about), and the Jacobian handed
// to Ceres is the structure's with those angles' share projected out, (I − Jθ·Jθ⁺)·J_s: exactly
// what eliminating one angle block per sample by the Schur complement leaves, computed in
// fixed-size arithmetic per sample instead of Ceres' general block machinery.

#include <ceres/cost_function.h>

#include <cstddef>
#include <vector>

#include "joint_residual.h"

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

/// Points `parameters` at Ceres' blocks (in StructureBlockSizes order) and copies the offset.
void BindParameters(const double* const* blocks, JointParameters* parameters);

class ProjectedSamplesCost final : public ceres::CostFunction {
 public:
  /// Samples [begin, end) of `samples` (not owned; must outlive the cost function).
  ProjectedSamplesCost(ProjectedSamples* samples, std::size_t begin, std::size_t end);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  ProjectedSamples* samples_;
  std::size_t begin_, end_;
  // The parameters of the last evaluation. Ceres asks for the Jacobian at the point it has just
  // evaluated and accepted, whose angles are then already solved.
  mutable std::vector<double> last_;
};

}  // namespace humsynth::synth::internal
