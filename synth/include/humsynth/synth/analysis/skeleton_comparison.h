#pragma once

/// How far a synthesized skeleton lies from a known one (a generated performer's truth), joint by
/// joint, in the two frames a biomechanist compares joints in:
/// - the world at the reference configuration, which is how skeleton.json states a joint. Every
///   pose is measured from the reference frame, so this carries that one frame's marker noise
///   (about 1° on a small cluster at 1 mm), however many frames were fitted;
/// - the segment each axis is fixed to (an R axis and a T joint's g1 in the parent, a T joint's
///   g2 in the child), the way joint coordinate systems are stated. The found segment frames are
///   tied to the true ones by their mean offset over every frame both track, so the reference
///   frame's noise drops out and what remains is the error of the structure itself.

#include <humsynth/synth/model/segment_frames.h>
#include <humsynth/synth/model/skeleton.h>

#include <string>
#include <vector>

namespace humsynth::synth {

struct JointDeviation {
  std::string joint;
  JointType type = JointType::kRigid;
  /// World at the reference, metres: S and T, centre to centre; R, the true centre's distance
  /// from the found axis line (where along a hinge its centre lies is not observable).
  double centre_m = 0.0;
  std::vector<double> axes_world_rad;  ///< R and T, per axis; empty for S and rigid
  /// R and T, per axis, in the segment it is fixed to; NaN where either segment's frame is not
  /// known at the reference.
  std::vector<double> axes_segment_rad;
};

/// The angle between two lines through the origin (an axis and its negative are one axis),
/// radians; atan2 keeps small angles exact where acos of a dot product near 1 cannot resolve
/// below √ε.
double AxisAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// The distance from point `p` to the line through `c` along `g` (any length), metres.
double LineDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& g);

/// Every joint of `found` that `truth` also has with the same type: a joint synthesized as another
/// type has no true structure to be compared with (an S lumbar, the default, where a generated
/// performer's trunk is rigid: its centre is wherever the fit put it), so it is left out; how
/// still it was is in its angles and observability. `found_frames` are the segment frames it was
/// synthesized from and `true_frames` the exact ones of the same capture (same frame count); both
/// skeletons must share their reference frame. Throws std::invalid_argument otherwise.
std::vector<JointDeviation> CompareToTruth(const Skeleton& found, const SegmentFrames& found_frames,
                                           const Skeleton& truth, const SegmentFrames& true_frames);

/// The worst of each kind over a skeleton's deviations; NaN segment angles are counted, not
/// compared.
struct WorstDeviations {
  double s_centre_m = 0.0;
  double t_world_rad = 0.0, r_world_rad = 0.0;      ///< axes in the world at the reference
  double t_segment_rad = 0.0, r_segment_rad = 0.0;  ///< axes in the segment each is fixed to
  int segment_unknown = 0;                          ///< segment angles that were NaN
};
WorstDeviations Worst(const std::vector<JointDeviation>& deviations);

}  // namespace humsynth::synth
