#include <humsynth/synth/math/error_metric.h>

#include <algorithm>
#include <cmath>

namespace humsynth::synth {

double PaperError(const DualQuaterniond& solution, const DualQuaterniond& data) {
  const auto q = solution.vector8();
  const auto p = data.vector8();
  return std::min((q - p).norm(), (q + p).norm());
}

double RotationError(const DualQuaterniond& solution, const DualQuaterniond& data) {
  const Eigen::Quaterniond delta = solution.rotation().conjugate() * data.rotation();
  // |w| folds the double cover so the answer is the shorter of the two ways round.
  return 2.0 * std::atan2(delta.vec().norm(), std::abs(delta.w()));
}

double PositionError(const DualQuaterniond& solution, const DualQuaterniond& data,
                     const Eigen::Vector3d& point) {
  return (solution.transformPoint(point) - data.transformPoint(point)).norm();
}

DisplacementError CompareDisplacements(const DualQuaterniond& solution, const DualQuaterniond& data,
                                       const Eigen::Vector3d& point) {
  return {PaperError(solution, data), PositionError(solution, data, point),
          RotationError(solution, data)};
}

void ErrorStatistics::Add(double value) {
  ++count_;
  sum_squares_ += value * value;
  max_ = std::max(max_, value);
}

double ErrorStatistics::Rms() const {
  return count_ == 0 ? 0.0 : std::sqrt(sum_squares_ / static_cast<double>(count_));
}

}  // namespace humsynth::synth
