#include "synthesis/internal/pseudo_inverse.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace humsynth::synth::internal {

Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& a, int* null_count) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double top = lambda.size() ? std::max(lambda.maxCoeff(), 0.0) : 0.0;
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(lambda.size());
  int nulls = 0;
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    if (top > 0 && lambda[k] > kRankTolerance * top) {
      inverse[k] = 1.0 / lambda[k];
    } else {
      ++nulls;
    }
  }
  if (null_count) *null_count = nulls;
  return eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace humsynth::synth::internal
