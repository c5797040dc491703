#pragma once

// One sample's residual in the paper's shape of the problem (`--solver blocks`): the structure's
// blocks and the sample's own angles are Ceres parameter blocks, and Ceres eliminates the angles
// by the Schur complement. The residual and its derivatives are joint_residual.h's closed forms,
// the projected solver's own, at a fraction of what automatic differentiation costs.

#include <ceres/cost_function.h>

#include <memory>
#include <vector>

#include "synthesis/internal/joint_residual.h"

namespace humsynth::synth::internal {

/// The structure as every sample's cost sees it, prepared once per point: Ceres evaluates every
/// sample at one point in turn, so the work PrepareJoint does is shared, not repeated per sample.
/// (Not thread-safe; the solver runs on one thread.)
class SharedStructure {
 public:
  /// `fixed`: the type, axes, offset basis and dual weight; the blocks supply the rest.
  explicit SharedStructure(const JointParameters& fixed);
  JointType type() const { return fixed_.type; }
  /// The structure's blocks, in SampleBlockCost's order.
  const std::vector<int>& sizes() const { return sizes_; }
  /// The prepared joint where the structure's blocks (the leading `sizes().size()`) are.
  const PreparedJoint& At(double const* const* blocks) const;

 private:
  JointParameters fixed_;
  std::vector<int> sizes_;
  mutable std::vector<double> last_;
  mutable PreparedJoint prepared_;
};

/// Parameter blocks: S: centre (3), offset (6), angles (3); T: centre (3), rotation (4),
/// offset (6), angles (2); R: line (6), offset (6), angle (1). The offset holds all six of
/// JointParameters::offset (its unused turn parameters get zero derivatives).
class SampleBlockCost final : public ceres::CostFunction {
 public:
  SampleBlockCost(std::shared_ptr<const SharedStructure> structure, const ResidualVector& data);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::shared_ptr<const SharedStructure> structure_;
  ResidualVector data_;
  int dof_;
};

}  // namespace humsynth::synth::internal
