#include "synthesis/internal/sample_block_cost.h"

#include <algorithm>

#include "synthesis/internal/projected_samples_cost.h"

namespace humsynth::synth::internal {

SharedStructure::SharedStructure(const JointParameters& fixed) : fixed_(fixed) {
  const int ambient = StructureAmbientSize(fixed.type);
  if (fixed.type == JointType::kUniversal) {
    sizes_ = {3, 4, 6};
  } else if (ambient > 0) {
    sizes_ = {ambient, 6};
  }
}

const PreparedJoint& SharedStructure::At(double const* const* blocks) const {
  // Compared in place: this runs once per sample and evaluation, and the blocks change only
  // between evaluations.
  bool same = !last_.empty();
  for (std::size_t b = 0, first = 0; same && b < sizes_.size(); first += sizes_[b], ++b) {
    same = std::equal(blocks[b], blocks[b] + sizes_[b], last_.begin() + first);
  }
  if (!same) {
    JointParameters p = fixed_;
    p.centre = blocks[0];
    if (p.type == JointType::kUniversal) p.rotation = blocks[1];
    std::copy(blocks[sizes_.size() - 1], blocks[sizes_.size() - 1] + 6, p.offset);
    prepared_ = PrepareJoint(p);
    last_ = Flatten(blocks, sizes_);
  }
  return prepared_;
}

SampleBlockCost::SampleBlockCost(std::shared_ptr<const SharedStructure> structure,
                                 const ResidualVector& data)
    : structure_(std::move(structure)), data_(data), dof_(DegreesOfFreedom(structure_->type())) {
  for (int size : structure_->sizes()) mutable_parameter_block_sizes()->push_back(size);
  mutable_parameter_block_sizes()->push_back(dof_);
  set_num_residuals(8);
}

bool SampleBlockCost::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const PreparedJoint& prepared = structure_->At(parameters);
  const std::vector<int>& sizes = structure_->sizes();
  const double* theta = parameters[sizes.size()];
  ResidualVector r;
  AngleJacobian d_theta;
  StructureJacobian d_structure;
  EvaluateJointResidual(prepared, data_, theta, &r, jacobians ? &d_theta : nullptr,
                        jacobians ? &d_structure : nullptr);
  std::copy(r.data(), r.data() + 8, residuals);
  if (!jacobians) return true;
  // Ceres' Jacobians are row-major, residuals × block; the structure's columns run on in
  // block order (StructureJacobian's layout).
  for (std::size_t b = 0, first = 0; b < sizes.size(); first += sizes[b], ++b) {
    if (!jacobians[b]) continue;
    for (int row = 0; row < 8; ++row) {
      for (int c = 0; c < sizes[b]; ++c) {
        jacobians[b][row * sizes[b] + c] = d_structure(row, static_cast<int>(first) + c);
      }
    }
  }
  if (double* angles = jacobians[sizes.size()]) {
    for (int row = 0; row < 8; ++row) {
      for (int k = 0; k < dof_; ++k) angles[row * dof_ + k] = d_theta(row, k);
    }
  }
  return true;
}

}  // namespace humsynth::synth::internal
