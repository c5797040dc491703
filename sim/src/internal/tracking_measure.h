#pragma once

// Comparing a simulated pose of the avatar with the captured segment frames, and summarising the
// per-frame errors of a run.

#include <humsynth/sim/replay.h>

#include <vector>

#include "replay_binding.h"

namespace humsynth::sim::internal {

/// The world poses a run compares: one per target, then one per marker (its site's position, no
/// rotation), then the pelvis frame's (identity when the model has none), read after
/// mj_kinematics.
using SitePoses = std::vector<synth::DualQuaterniond>;
void ReadSitePoses(const ReplayBinding& binding, const mjData& data, SitePoses& poses);

/// The poses at `alpha` of the way from `before` to `after` (positions linear, rotations by
/// slerp): between two simulation steps a millisecond apart, this differs from the kinematics of
/// the interpolated state by about a·dt²/8, micrometres for a hand, and costs no mj_kinematics.
void InterpolatePoses(const SitePoses& before, const SitePoses& after, double alpha,
                      SitePoses& poses);

/// Appends one frame's errors to `run.errors` (one per target) and `run.marker_errors` (one per
/// marker): the simulated `poses` against capture frame `frame`, in the world (driven) or the
/// pelvis segment frame (fixed). NaN where the capture does not track the target's segment or
/// see the marker, or (fixed) does not track the pelvis, in that frame.
void MeasureFrame(const ReplayBinding& binding, const SitePoses& poses, int frame, RootMode root,
                  ReplayRun& run);

/// Fills run.segments, run.ends and run.chains from run.errors, and run.marker_summary,
/// per_marker and marker_segments from run.marker_errors.
void Summarise(ReplayRun& run);

/// Running peak and RMS of each hinge's generalized force.
class TorqueAccumulator {
 public:
  explicit TorqueAccumulator(std::size_t hinges) : sum_squares_(hinges, 0.0), peak_(hinges, 0.0) {}
  void Add(std::size_t hinge, double value) {
    sum_squares_[hinge] += value * value;
    peak_[hinge] = std::max(peak_[hinge], std::abs(value));
  }
  void Count() { ++samples_; }
  std::vector<TorqueSummary> Summary() const;

 private:
  std::vector<double> sum_squares_, peak_;
  long samples_ = 0;
};

}  // namespace humsynth::sim::internal
