#include <ceres/jet.h>
#include <humsynth/synth/synthesis/joint_estimate.h>
#include <humsynth/synth/synthesis/joint_ik.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "synthesis/internal/joint_displacement.h"

namespace humsynth::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Jet = ceres::Jet<double, 3>;

}  // namespace

void SolveJointAngles(const Joint& joint, const DualQuaterniond& relative, const double* previous,
                      double* angles, const JointIkOptions& options, const Eigen::Vector3d& point) {
  const int dof = joint.Dof();
  if (dof == 0) return;
  // Work about `point`, as the structure fit does.
  Joint local = joint;
  local.center -= point;
  const DualQuaterniond to_local = DualQuaterniond::FromTranslation(-point);
  const DualQuaterniond from_local = DualQuaterniond::FromTranslation(point);
  const DualQuaterniond x = to_local * relative * from_local;
  const DualQuaterniond offset = to_local * options.offset * from_local;
  const DualQuaternion<Jet> offset_jet = offset.cast<Jet>();
  // The closed-form start decomposes X·K⁻¹, the motion the hinges alone make.
  EstimateAngles(local, (x * offset.inverse()).real(), angles);
  if (previous) {
    for (int k = 0; k < dof; ++k)
      angles[k] += 2 * kPi * std::round((previous[k] - angles[k]) / (2 * kPi));
  }
  // J(θ + 2π) = −J(θ): compare against the data's sign that matches the start.
  Eigen::Matrix<double, 8, 1> data = x.vector8();
  if ((local.Displacement(angles) * offset).vector8().dot(data) < 0) data = -data;
  Eigen::Matrix<double, 8, 1> weight;
  weight << 1, 1, 1, 1, options.dual_weight, options.dual_weight, options.dual_weight,
      options.dual_weight;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    Jet theta[3];
    for (int k = 0; k < dof; ++k) theta[k] = Jet(angles[k], k);
    const Eigen::Matrix<Jet, 8, 1> m =
        (internal::DisplacementAt(local, theta) * offset_jet).vector8();
    Eigen::Matrix<double, 8, 3> jac = Eigen::Matrix<double, 8, 3>::Zero();
    Eigen::Matrix<double, 8, 1> r;
    for (int i = 0; i < 8; ++i) {
      r[i] = weight[i] * (m[i].a - data[i]);
      for (int k = 0; k < dof; ++k) jac(i, k) = weight[i] * m[i].v[k];
    }
    const Eigen::MatrixXd j = jac.leftCols(dof);
    const Eigen::VectorXd step = (j.transpose() * j).ldlt().solve(-j.transpose() * r);
    if (!step.allFinite()) break;
    for (int k = 0; k < dof; ++k) angles[k] += step[k];
    if (step.norm() < 1e-13) break;
  }
}

}  // namespace humsynth::synth
