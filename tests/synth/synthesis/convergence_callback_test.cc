// When a joint's fit stops (synth/src/internal/convergence_callback.h), on scripted iterations:
// the numbers are chosen so that each rule alone decides, and each expectation follows from the
// rule's arithmetic ((δ/σ)² = Gauss–Newton decrease · ν / 2c against the bound 0.1² = 0.01).

#include "synthesis/internal/convergence_callback.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace humsynth::synth::internal {
namespace {

// With ν = 2 and cost c = 1, (δ/σ)² is the Gauss–Newton decrease itself.
constexpr double kRedundancy = 2.0;

ceres::IterationSummary Iteration(int index, double cost = 1.0, double cost_change = 1.0) {
  ceres::IterationSummary s;
  s.iteration = index;
  s.step_is_successful = true;
  s.cost = cost;
  s.cost_change = cost_change;
  return s;
}

// A callback whose Gauss–Newton steps, in (δ/σ)², are `steps` in turn.
struct Scripted {
  std::vector<double> steps;
  std::size_t next = 0;
  std::function<double()> newton() {
    return [this] { return steps[next++]; };
  }
};

TEST(ConvergenceCallback, ExactDataStopsAtTheRoundingFloor) {
  ConvergenceCallback done(1000, kRedundancy);
  // 1000 residuals of 1e-14: ½·1000·1e-28 is the floor.
  EXPECT_EQ(done(Iteration(0, 0.5 * 1000 * 1e-28)), ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_EQ(done(Iteration(0, 1e-20)), ceres::SOLVER_CONTINUE);
  EXPECT_FALSE(done.take_step());
}

TEST(ConvergenceCallback, AnAcceptedStepUnderATenthOfSigmaEnds) {
  ConvergenceCallback done(1000, kRedundancy);
  // Δc·ν/c = 0.004·2 = 0.008 ≤ 0.01; 0.006·2 = 0.012 is not.
  EXPECT_EQ(done(Iteration(1, 1.0, 0.006)), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(done(Iteration(1, 1.0, 0.004)), ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_FALSE(done.take_step());
}

TEST(ConvergenceCallback, TakesTheStepOnceTheMeasuredRateSaysItLandsWithinATenthOfSigma) {
  Scripted script{{100.0, 1.0}};
  ConvergenceCallback done(1000, kRedundancy, script.newton());
  // The first step (100) has no rate yet; the second (1) gives ρ = √(1/100) = 0.1, and
  // ρ²·1 = 0.01 is within the bound, so that step is taken unchecked.
  EXPECT_EQ(done(Iteration(0)), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(done(Iteration(1)), ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_TRUE(done.take_step());
  EXPECT_DOUBLE_EQ(done.rate(), 0.1);
}

TEST(ConvergenceCallback, AHandedOverRateDecidesTheFirstStep) {
  Scripted script{{40.0}};
  ConvergenceCallback small(1000, kRedundancy, script.newton(), 0.01);  // 1e-4·40 = 0.004
  EXPECT_EQ(small(Iteration(0)), ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_TRUE(small.take_step());
  Scripted again{{40.0}};
  ConvergenceCallback large(1000, kRedundancy, again.newton(), 0.02);  // 4e-4·40 = 0.016
  EXPECT_EQ(large(Iteration(0)), ceres::SOLVER_CONTINUE);
  EXPECT_FALSE(large.take_step());
}

TEST(ConvergenceCallback, GoesOnUntilTheRateIsSmallEnoughForTheNextFitsStep) {
  // Steps 900 then 0.4 measure ρ = √(0.4/900) ≈ 0.021: enough to take this fit's own 0.4
  // unchecked (ρ²·0.4 ≈ 1.8e-4), not the 60 the next fit will start with (ρ²·60 ≈ 0.027).
  Scripted alone{{900.0, 0.4}};
  ConvergenceCallback own(1000, kRedundancy, alone.newton());
  EXPECT_EQ(own(Iteration(0)), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(own(Iteration(1)), ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_TRUE(own.take_step());

  // With that next fit, it goes on; the next step, 4e-5, is under the bound itself (converged)
  // and measures ρ = √(4e-5/0.4) = 0.01 nearer the optimum, the rate handed over.
  Scripted handing_over{{900.0, 0.4, 4e-5}};
  ConvergenceCallback first(1000, kRedundancy, handing_over.newton(), std::nan(""), true, 60.0);
  EXPECT_EQ(first(Iteration(0)), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(first(Iteration(1)), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(first(Iteration(2)), ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_FALSE(first.take_step());
  EXPECT_NEAR(first.rate(), 0.01, 1e-15);
}

TEST(ConvergenceCallback, NeverTakesAStepItMayNot) {
  Scripted script{{100.0, 1.0}};
  ConvergenceCallback checked(1000, kRedundancy, script.newton(), std::nan(""), false);
  EXPECT_EQ(checked(Iteration(0)), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(checked(Iteration(1)), ceres::SOLVER_CONTINUE);
  EXPECT_FALSE(checked.take_step());
}

TEST(ConvergenceCallback, ARobustLossLeavesTheEndToCeres) {
  Scripted script{{1e-6}};
  ConvergenceCallback robust(1000, 0.0, script.newton());
  EXPECT_EQ(robust(Iteration(1, 1.0, 1e-12)), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(script.next, 0u);  // the Gauss–Newton step was not even asked for
}

}  // namespace
}  // namespace humsynth::synth::internal
