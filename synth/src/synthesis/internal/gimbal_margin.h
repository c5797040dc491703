#pragma once

// How near an S joint's decomposition comes to gimbal lock, for synthesis' triad choice and the
// marker fit's alike.

#include <algorithm>
#include <cmath>
#include <vector>

namespace humsynth::synth::internal {

/// Nearest the middle angle of an S joint's samples (`angles`: three per sample, NaN samples
/// skipped) comes to gimbal lock, an odd multiple of 90°: the distance is taken to the nearest
/// one, so angles continued past ±180° count as the rotation they are. π/2 with no sample.
inline double GimbalMargin(const std::vector<double>& angles) {
  double margin = M_PI / 2;
  for (std::size_t i = 1; i < angles.size(); i += 3) {
    if (std::isnan(angles[i])) continue;
    margin = std::min(margin, std::abs(std::remainder(angles[i] - M_PI / 2, M_PI)));
  }
  return margin;
}

}  // namespace humsynth::synth::internal
