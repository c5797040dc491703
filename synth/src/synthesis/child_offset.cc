#include "synthesis/internal/child_offset.h"

namespace humsynth::synth::internal {

ceres::Manifold* OffsetManifold(JointType type) {
  switch (type) {
    case JointType::kUniversal:
      return new ceres::SubsetManifold(6, {1, 2});
    case JointType::kRevolute:
      return new ceres::SubsetManifold(6, {2});
    default:
      return new ceres::SubsetManifold(6, {0, 1, 2});
  }
}

}  // namespace humsynth::synth::internal
