#pragma once

/// Joint trajectories: the root pose and every hinge angle per capture frame. Their file,
/// trajectory.csv, is io/trajectory_csv.h.

#include <humsynth/synth/math/dual_quaternion.h>

#include <string>
#include <vector>

namespace humsynth::synth {

struct Trajectory {
  std::vector<std::string> hinges;  ///< MJCF order
  std::vector<double> time_s;
  std::vector<DualQuaterniond> root;  ///< world ← pelvis frame per frame
  /// Frame-major: angles[frame * hinges.size() + hinge], radians from the reference; NaN where
  /// unknown.
  std::vector<double> angles;

  int FrameCount() const { return static_cast<int>(time_s.size()); }
  double Angle(int frame, int hinge) const { return angles[frame * hinges.size() + hinge]; }
};

}  // namespace humsynth::synth
