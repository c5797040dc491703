#pragma once

// The Gauss–Newton step of the projected solver's structure, from the information its compressed
// costs keep of their last evaluation: what ConvergenceCallback measures the fit's end by, and the
// step that ends the fit when the rate of convergence says it lands within 0.1σ.

#include <ceres/problem.h>

#include <vector>

#include "synthesis/internal/projected_samples_cost.h"

namespace humsynth::synth::internal {

/// The Gauss–Newton step from the point `blocks` hold, on the blocks' manifolds (a step off
/// them, like a quaternion's length, is none LM can take), from the Gauss–Newton information
/// the `costs` keep of their last evaluations, stacked: δ = −(R·T)⁺·r̃, T the manifolds' tangent
/// bases. Gives the decrease of |r|² it promises (r̃'s share in the range of R·T), NaN when a
/// cost did not last evaluate there; with `take`, also moves the blocks by it.
double GaussNewtonStep(const ceres::Problem& problem, const std::vector<double*>& blocks,
                       const std::vector<int>& sizes,
                       const std::vector<ProjectedSamplesCost*>& costs, bool take = false);

}  // namespace humsynth::synth::internal
