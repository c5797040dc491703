#pragma once

/// Segment frames from marker clusters: per frame, the least-squares rigid motion of each
/// segment's visible markers (at least 3) away from their shape at the reference frame.

#include <humsynth/synth/model/marker_capture.h>
#include <humsynth/synth/model/marker_set.h>
#include <humsynth/synth/model/segment_frames.h>

#include <optional>
#include <vector>

namespace humsynth::synth {

/// The rotation r and translation t minimising Σ‖r·a_k + t − b_k‖² over corresponding points
/// (Horn's closed form with unit quaternions), and the RMS residual. Needs ≥ 3 points that are
/// not collinear; `valid` is false otherwise.
struct RigidFit {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rms_m = 0.0;
  bool valid = false;
};
RigidFit FitRigidMotion(const std::vector<Eigen::Vector3d>& a,
                        const std::vector<Eigen::Vector3d>& b);

struct SegmentFitOptions {
  /// The capture's up axis ('x', 'y', 'z'); 0 means the file's usual one (MarkerCapture::up_axis).
  char up = 0;
  /// The reference configuration; default: the first frame in which every segment is tracked.
  std::optional<int> reference_frame;
  /// Visible markers spread less than this (RMS distance from their best line, metres) leave the
  /// segment's rotation undetermined in that frame, so it is not tracked there.
  double min_spread_m = 2e-3;
};

/// The markers `set` names that `capture` holds, each label once in the set's order, converted to
/// the Z-up world with `up` ('x', 'y', 'z'; 0 for the capture's usual axis).
WorldMarkers MarkersInWorld(const MarkerCapture& capture, const MarkerSet& set, char up = 0);

/// Fits every segment of `set` in every frame of `capture` (docs/file-formats.md, "Segment
/// frames"). Segments with fewer than 3 markers present in the file, or never tracked, are left
/// out with a message; `markers` holds MarkersInWorld(capture, set, up); markers hidden at the reference frame are placed into the reference shape
/// from the nearest frame where they and 3 others are visible. Throws InputError when no frame can
/// serve as the reference or `reference_frame` is out of range or leaves a segment untracked.
SegmentFrames FitSegmentFrames(const MarkerCapture& capture, const MarkerSet& set,
                               const SegmentFitOptions& options = {});

}  // namespace humsynth::synth
