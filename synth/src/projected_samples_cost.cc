#include "internal/projected_samples_cost.h"

#include <Eigen/Cholesky>

namespace humsynth::synth::internal {
namespace {

// J_s − Jθ·(JθᵀJθ)⁻¹·JθᵀJ_s for the first `Dof` angle columns. Lazy (coefficient-wise)
// products: these sizes are below what Eigen's blocked matrix product pays off for.
template <int Dof>
void ProjectOutAngles(const AngleJacobian& j_theta, StructureJacobian* j_s) {
  const Eigen::Matrix<double, 8, Dof> a = j_theta.leftCols<Dof>();
  const Eigen::Matrix<double, Dof, Dof> normal = a.transpose().lazyProduct(a);
  const Eigen::Matrix<double, Dof, kMaxAmbient> coupling = a.transpose().lazyProduct(*j_s);
  const Eigen::Matrix<double, Dof, kMaxAmbient> solved = normal.llt().solve(coupling);
  j_s->noalias() -= a.lazyProduct(solved);
}

}  // namespace

std::vector<int> OffsetParameters(JointType type) {
  switch (type) {
    case JointType::kSpherical:
      return {3, 4, 5};
    case JointType::kUniversal:
      return {0, 3, 4, 5};
    case JointType::kRevolute:
      return {0, 1, 3, 4, 5};
    case JointType::kRigid:
      break;
  }
  return {};
}

std::vector<int> StructureBlockSizes(JointType type) {
  const int offset = static_cast<int>(OffsetParameters(type).size());
  switch (type) {
    case JointType::kSpherical:
      return {3, offset};
    case JointType::kUniversal:
      return {3, 4, offset};
    case JointType::kRevolute:
      return {6, offset};
    case JointType::kRigid:
      break;
  }
  return {};
}

void BindParameters(const double* const* blocks, JointParameters* parameters) {
  parameters->centre = blocks[0];
  const double* offset = blocks[1];
  if (parameters->type == JointType::kUniversal) {
    parameters->rotation = blocks[1];
    offset = blocks[2];
  }
  const std::vector<int> used = OffsetParameters(parameters->type);
  for (std::size_t k = 0; k < used.size(); ++k) parameters->offset[used[k]] = offset[k];
}

ProjectedSamplesCost::ProjectedSamplesCost(ProjectedSamples* samples, std::size_t begin,
                                           std::size_t end)
    : samples_(samples), begin_(begin), end_(end) {
  set_num_residuals(static_cast<int>(8 * (end - begin)));
  for (int size : StructureBlockSizes(samples->fixed.type)) {
    mutable_parameter_block_sizes()->push_back(size);
  }
}

bool ProjectedSamplesCost::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  JointParameters p = samples_->fixed;
  BindParameters(parameters, &p);
  const int dof = DegreesOfFreedom(p.type);
  const std::vector<int> sizes = StructureBlockSizes(p.type);
  // The Jacobian's columns per block: the structure's ambient ones, then the offset's used ones.
  std::vector<int> columns;
  for (int k = 0; k < StructureAmbientSize(p.type); ++k) columns.push_back(k);
  for (int k : OffsetParameters(p.type)) columns.push_back(StructureAmbientSize(p.type) + k);
  std::vector<double> now;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    now.insert(now.end(), parameters[b], parameters[b] + sizes[b]);
  }
  const bool solved = jacobians && now == last_;
  last_ = std::move(now);
  ResidualVector r;
  AngleJacobian j_theta;
  StructureJacobian j_s;
  for (std::size_t i = begin_; i < end_; ++i) {
    double* theta = samples_->angles + samples_->angle_offset[i];
    if (!solved && !SolveSampleAngles(p, samples_->data[i], theta)) {
      last_.clear();
      return false;
    }
    EvaluateJointResidual(p, samples_->data[i], theta, &r, &j_theta, jacobians ? &j_s : nullptr);
    const std::size_t row = 8 * (i - begin_);
    Eigen::Map<ResidualVector>(residuals + row) = r;
    if (!jacobians) continue;
    switch (dof) {
      case 1:
        ProjectOutAngles<1>(j_theta, &j_s);
        break;
      case 2:
        ProjectOutAngles<2>(j_theta, &j_s);
        break;
      default:
        ProjectOutAngles<3>(j_theta, &j_s);
        break;
    }
    for (std::size_t b = 0, first = 0; b < sizes.size(); first += sizes[b], ++b) {
      if (!jacobians[b]) continue;
      double* out = jacobians[b] + row * sizes[b];
      for (int i_row = 0; i_row < 8; ++i_row) {
        for (int k = 0; k < sizes[b]; ++k) *out++ = j_s(i_row, columns[first + k]);
      }
    }
  }
  return true;
}

}  // namespace humsynth::synth::internal
