#include "synthesis/internal/sample_subset.h"

namespace humsynth::synth::internal {

bool SplitEvenSubset(const ProjectedSamples& all, ProjectedSamples* subset,
                     ProjectedSamples* rest) {
  if (all.data.size() < 2 * kSubsetSamples) return false;
  const std::size_t stride = all.data.size() / kSubsetSamples;
  for (ProjectedSamples* part : {subset, rest}) {
    part->fixed = all.fixed;
    part->angles = all.angles;
  }
  for (std::size_t i = 0; i < all.data.size(); ++i) {
    ProjectedSamples& part = i % stride == 0 ? *subset : *rest;
    part.data.push_back(all.data[i]);
    part.angle_offset.push_back(all.angle_offset[i]);
  }
  return true;
}

}  // namespace humsynth::synth::internal
