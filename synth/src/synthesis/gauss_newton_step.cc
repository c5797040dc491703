#include "synthesis/internal/gauss_newton_step.h"

#include <ceres/manifold.h>

#include <algorithm>
#include <limits>

#include "synthesis/internal/pseudo_inverse.h"

namespace humsynth::synth::internal {

double GaussNewtonStep(const ceres::Problem& problem, const std::vector<double*>& blocks,
                       const std::vector<int>& sizes,
                       const std::vector<ProjectedSamplesCost*>& costs, bool take) {
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd root;
  Eigen::VectorXd residual;
  for (const ProjectedSamplesCost* cost : costs) {
    Eigen::MatrixXd own_root;
    Eigen::VectorXd own_residual;
    if (!cost->LastInformationAt(blocks.data(), &own_root, &own_residual)) return kUnknown;
    root.conservativeResize(root.rows() + own_root.rows(), own_root.cols());
    root.bottomRows(own_root.rows()) = own_root;
    residual.conservativeResize(residual.size() + own_residual.size());
    residual.tail(own_residual.size()) = own_residual;
  }
  if (costs.empty()) return kUnknown;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<RowMajor> bases;
  int columns = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (problem.IsParameterBlockConstant(blocks[b])) {
      bases.emplace_back(sizes[b], 0);
    } else if (const ceres::Manifold* manifold = problem.GetManifold(blocks[b])) {
      bases.emplace_back(sizes[b], manifold->TangentSize());
      if (!manifold->PlusJacobian(blocks[b], bases.back().data())) return kUnknown;
    } else {
      bases.push_back(RowMajor::Identity(sizes[b], sizes[b]));
    }
    columns += static_cast<int>(bases.back().cols());
  }
  Eigen::MatrixXd tangent = Eigen::MatrixXd::Zero(root.cols(), columns);
  for (std::size_t b = 0, row = 0, column = 0; b < bases.size(); ++b) {
    tangent.block(row, column, bases[b].rows(), bases[b].cols()) = bases[b];
    row += bases[b].rows();
    column += bases[b].cols();
  }
  const Eigen::MatrixXd a = root * tangent;
  const Eigen::VectorXd gradient = a.transpose() * residual;
  const Eigen::VectorXd step = -PseudoInverse(a.transpose() * a) * gradient;
  const double decrease = -gradient.dot(step);
  if (!take || !step.allFinite()) return decrease;
  for (std::size_t b = 0, column = 0; b < blocks.size(); column += bases[b].cols(), ++b) {
    if (bases[b].cols() == 0) continue;
    const Eigen::VectorXd delta = step.segment(column, bases[b].cols());
    if (const ceres::Manifold* manifold = problem.GetManifold(blocks[b])) {
      std::vector<double> moved(sizes[b]);
      if (!manifold->Plus(blocks[b], delta.data(), moved.data())) return kUnknown;
      std::copy(moved.begin(), moved.end(), blocks[b]);
    } else {
      Eigen::Map<Eigen::VectorXd>(blocks[b], sizes[b]) += delta;
    }
  }
  return decrease;
}

}  // namespace humsynth::synth::internal
