#pragma once

// The even subset of a joint's samples that the projected solver fits first: its optimum is a
// few of the structure's σ from the optimum of all, so the fit of all can end in one
// Gauss–Newton step from there (joint_synthesis.cc, FitSubset).

#include <cstddef>

#include "synthesis/internal/projected_samples_cost.h"

namespace humsynth::synth::internal {

// Large enough that the subset's σ is within a few of all samples' even for 3 unknowns a
// sample, small enough to cost a fraction of a pass.
constexpr std::size_t kSubsetSamples = 200;

/// With at least 2·kSubsetSamples samples in `all`, puts every k-th of them (kSubsetSamples to
/// 2·kSubsetSamples) in `subset` and the others in `rest`, both sharing `all`'s structure and
/// angles, and returns true; with fewer, leaves both alone and returns false.
bool SplitEvenSubset(const ProjectedSamples& all, ProjectedSamples* subset, ProjectedSamples* rest);

}  // namespace humsynth::synth::internal
