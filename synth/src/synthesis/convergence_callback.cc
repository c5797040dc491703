#include "synthesis/internal/convergence_callback.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace humsynth::synth::internal {

ConvergenceCallback::ConvergenceCallback(std::size_t residuals, double redundancy,
                                         std::function<double()> newton_step, double rate,
                                         bool may_take_step, double next_step)
    : floor_(0.5 * 1e-28 * static_cast<double>(residuals)),
      redundancy_(redundancy),
      newton_step_(std::move(newton_step)),
      rate_(rate),
      may_take_step_(may_take_step),
      next_step_(next_step) {}

ceres::CallbackReturnType ConvergenceCallback::operator()(const ceres::IterationSummary& summary) {
  if (summary.cost <= floor_) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  if (redundancy_ <= 0) return ceres::SOLVER_CONTINUE;
  constexpr double kStepInSigma = 0.1;
  constexpr double kBound = kStepInSigma * kStepInSigma;
  if (summary.iteration > 0 && summary.step_is_successful &&
      summary.cost_change * redundancy_ <= kBound * summary.cost) {
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  if (!newton_step_ || (summary.iteration > 0 && !summary.step_is_successful)) {
    return ceres::SOLVER_CONTINUE;
  }
  const double step = newton_step_() * redundancy_ / (2 * summary.cost);  // (δ/σ)²
  if (!(step >= 0)) return ceres::SOLVER_CONTINUE;
  if (previous_ > 0) rate_ = std::sqrt(step / previous_);
  previous_ = step;
  if (step <= kBound) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  if (may_take_step_ && rate_ * rate_ * std::max(step, next_step_) <= kBound) {
    take_step_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  return ceres::SOLVER_CONTINUE;
}

}  // namespace humsynth::synth::internal
