#pragma once

/// Segment frames (docs/file-formats.md): for every segment and capture frame, the rigid pose of
/// the segment in the Z-up world. At the reference frame every segment frame is world-aligned with
/// its origin at the cluster centroid (markers) or the joint (BVH), so joint centres and axes
/// found from these frames are directly in world coordinates there.

#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/world_markers.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace humsynth::synth {

/// One segment's trajectory.
struct SegmentTrack {
  std::string name;
  /// world ← segment per frame (unit); identity where untracked.
  std::vector<DualQuaterniond> pose;
  /// 1 where the segment was fitted in that frame; untracked frames are never invented.
  std::vector<std::uint8_t> tracked;
  /// RMS distance of the visible markers from the fitted cluster, metres; NaN where untracked,
  /// 0 for segments taken straight from BVH joints.
  std::vector<double> residual_m;
  /// The labels that moved with the segment (empty for BVH).
  std::vector<std::string> markers;
  /// Per marker, its position in the world at the reference configuration as the whole capture
  /// shows it: the mean over the other tracked frames of pose(ref)·pose(f)⁻¹·marker(f), which
  /// averages away the noise of the one reference frame that every pose is measured from.
  /// Empty for BVH.
  std::vector<Eigen::Vector3d> marker_shape;
  /// Per marker, where the reference frame itself saw it; NaN where it was hidden there.
  /// Synthesis refines each segment's reference pose from these with its joint's lever arm.
  std::vector<Eigen::Vector3d> reference_markers;

  int TrackedCount() const;
};

/// All segment trajectories of one capture.
struct SegmentFrames {
  std::string source;  ///< the capture file
  double rate_hz = 0.0;
  int frame_count = 0;
  int reference_frame = 0;  ///< index of the reference configuration (the paper's t0)
  /// Segments tracked in at least one frame, in Segments() order.
  std::vector<SegmentTrack> segments;
  /// Plain-words notes: segments left out and why, frames dropped, and similar.
  std::vector<std::string> messages;
  /// The markers the clusters were fitted to, in the world; empty for BVH.
  WorldMarkers markers;

  /// nullptr when the segment is not tracked anywhere.
  const SegmentTrack* find(std::string_view name) const;
};

/// The rotation that takes a file's axes with `up` ('x', 'y' or 'z') as the vertical to the
/// Z-up world, keeping the frame right-handed: identity for 'z', +90° about x for 'y' (y → z),
/// −90° about y for 'x' (x → z). Throws InputError for anything else.
Eigen::Matrix3d UpAxisRotation(char up);

}  // namespace humsynth::synth
