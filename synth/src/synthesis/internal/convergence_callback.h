#pragma once

// When a joint's Levenberg–Marquardt fit may stop: two ends Ceres' relative tolerances do not
// know of.
// - Exact data (BVH joints, noise-free tests) keep iterating on rounding noise: stop once the mean
//   squared residual per coefficient is at double rounding level (1e-28, i.e. residuals of
//   ~1e-14).
// - Noisy data: the structure's own σ is the yardstick (residual variance 2c/ν, ν the
//   redundancy). A step δ that lowers the cost by Δc = ½δᵀHδ is (δ/σ)² = Δc·ν/c long in σ.
//   Stop once the step just accepted, or the Gauss–Newton step from the current point (when
//   the solver can say it without another pass: `newton_step`, the |r|² it would remove), is
//   under 0.1σ. The first leaves ~1e-3σ to go, Gauss–Newton being linear at a rate ρ of the
//   residuals' size (≲1e-2 here); the second ~0.1σ, a 1 % rise of the error variance.
//   And once ρ is known, measured as the ratio of two successive Gauss–Newton steps (or handed
//   over from a fit of a subset of the samples), a step with ρ·δ under 0.1σ is one to take
//   without Ceres checking it by another pass: `take_step()` says so.

#include <ceres/iteration_callback.h>

#include <cstddef>
#include <functional>
#include <limits>

namespace humsynth::synth::internal {

class ConvergenceCallback : public ceres::IterationCallback {
 public:
  /// `residuals`: how many the fit has (for the rounding floor); `redundancy`: ν, or ≤ 0 when
  /// the cost is no residual variance (a robust loss), which leaves the end to Ceres.
  /// `rate`: ρ handed over, NaN if unknown. `next_step`: the (δ/σ)² the fit that follows this
  /// one will start with; a step is taken unchecked only if ρ is small enough for that one too.
  ConvergenceCallback(std::size_t residuals, double redundancy,
                      std::function<double()> newton_step = nullptr,
                      double rate = std::numeric_limits<double>::quiet_NaN(),
                      bool may_take_step = true, double next_step = 0.0);
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override;
  /// The fit ended with a Gauss–Newton step still to take, which ρ says lands within 0.1σ.
  bool take_step() const { return take_step_; }
  double rate() const { return rate_; }

 private:
  double floor_;
  double redundancy_;
  std::function<double()> newton_step_;
  double rate_;
  bool may_take_step_;
  double next_step_;
  double previous_ = 0.0;
  bool take_step_ = false;
};

}  // namespace humsynth::synth::internal
