#pragma once

/// Whole-body inverse kinematics on markers: for every frame, the root pose and every hinge angle
/// that bring the model's markers (Skeleton::markers) closest to the captured ones, with the
/// structure fixed.
///
/// Real captures are not ideal, and the fit is made for them:
/// - each marker's distance is weighted by a Cauchy loss of scale `robust_scale_m`, so a marker
///   that swaps labels or jumps pulls far less than one that is where it should be; a sample whose
///   distance exceeds `reject_m` is counted as rejected (per marker, named in the messages);
/// - a missing marker is simply absent;
/// - every hinge is pulled weakly towards its value in the previous frame, so a segment with
///   fewer than three visible markers is held by its joints instead of drifting;
/// - hinge angles stay inside the range synthesis observed, widened by `range_margin_rad` (a range
///   a turn wide or more, from angles that wrapped, limits nothing);
/// - each frame starts from the previous one, so angles are continuous; a pose taken from `start`
///   is first moved by whole turns per hinge to the branch of the frames before (or of the range),
///   so the series never steps by 2π.

#include <humsynth/synth/model/skeleton.h>
#include <humsynth/synth/model/trajectory.h>
#include <humsynth/synth/model/world_markers.h>

#include <string>
#include <vector>

namespace humsynth::synth {

struct MarkerIkOptions {
  /// Scale of the Cauchy loss on each marker's distance, metres: soft-tissue motion on a real
  /// capture is 5–20 mm, a swapped label is a decimetre or more.
  double robust_scale_m = 0.02;
  /// A sample farther than this from the model's marker after the fit counts as rejected.
  double reject_m = 0.06;
  /// Weight of the pull towards the previous frame's angles, as metres of marker distance per
  /// radian. Against a hinge its markers see from 10 cm (0.03 m²/rad² for three of them) it
  /// weighs 0.3 %; it holds a segment no marker sees, and a combination the markers barely see:
  /// a straight arm's rotation about the humerus, which the shoulder's and elbow's collinear
  /// hinges trade between them (Plug-in Gait's static trial spun them at 150 rad/s under 1 mm/rad).
  /// Its lag keeps noise-free markers within 0.003 mm.
  double hold_m_per_rad = 1e-2;
  /// Added on both sides of each hinge's observed range (SkeletonJoint::hinge_ranges). That range
  /// comes from the segment frames, whose decomposition into angles can differ from the whole-body
  /// fit's near an S joint's gimbal lock: a narrow margin holds a hinge at its limit there.
  double range_margin_rad = 0.5;
  /// Gauss–Newton steps per frame at most; a frame stops earlier once a step moves every marker
  /// by less than `tolerance_m`.
  int max_iterations = 12;
  double tolerance_m = 3e-4;

  /// Throws InputError naming the bad option.
  void Validate() const;
};

struct MarkerIkResult {
  /// The skeleton's hinges, the capture's frames: the root pose (world ← root segment frame, as
  /// trajectory.csv holds it) and the angles of every frame.
  Trajectory trajectory;
  /// Per frame: rms distance between the model's and the captured markers over the markers
  /// visible there, metres; NaN where none is and in held frames (not fitted).
  std::vector<double> rms_m;
  /// Per Skeleton::markers entry: samples farther than reject_m after the fit.
  std::vector<int> rejected;
  /// Frames with too few visible markers to fit, which kept the previous frame's angles and
  /// orientation, the root only moved by the visible markers' mean miss.
  int held_frames = 0;
  int iterations = 0;  ///< Gauss–Newton steps over all frames
  /// Plain words: markers rejected and how often, frames held.
  std::vector<std::string> messages;
};

/// Fits every frame of `markers` (captured, in the world). `start` (the segment-frame
/// trajectory of the same frames, or any trajectory of the skeleton's hinges) gives the first
/// frame's starting pose, and the pose of any frame the markers cannot fix before one they can.
/// Throws std::invalid_argument when `start`'s hinges or frame count do not match.
MarkerIkResult SolveMarkerIk(const Skeleton& skeleton, const WorldMarkers& markers,
                             const Trajectory& start, const MarkerIkOptions& options = {});

}  // namespace humsynth::synth
