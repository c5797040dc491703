#pragma once

/// The synthesized (or true) skeleton. Structure only: per-frame angles live in a Trajectory (the
/// Model/Data split). Its file, skeleton.json, is io/skeleton_json.h.

#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/model/joint_models.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace humsynth::synth {

/// RMS and maximum of one error measure over the frames a joint was fitted to.
struct ErrorPair {
  double rms = 0.0;
  double max = 0.0;
};

/// A joint's fit errors: the paper's 8-component norm, metres and radians.
struct JointErrors {
  ErrorPair dq;
  ErrorPair position_m;
  ErrorPair rotation_rad;
};

/// The observed range of one hinge angle, radians from the reference configuration.
struct HingeRange {
  std::string hinge;
  double min = 0.0;
  double max = 0.0;
};

/// How well the motion determines a joint's structure: standard deviations from the Jacobian at
/// the solution. Two terms: (1) the Gauss–Newton covariance of the structure parameters with
/// every frame's angles eliminated (the Schur complement H of JᵀJ), scaled by the residual
/// variance 2·cost / (8n − parameters): per-frame noise, which averages down with the frames;
/// (2) the reference frame's noise, which every sample shares (X^i = E_p*·X^i·E_c) and so never
/// averages down: the segment poses' per-frame rotation and translation noise are estimated from
/// the real and dual residuals, and the same noise on both reference poses is propagated through
/// H⁺·Σ JₛᵀQᵢGᵢ. Without (2) the S centre σ comes out 10–50× below the actual error on noisy
/// data. Each σ is along its largest principal direction. Directions the data do not determine
/// at all (numerically null) are left out of the σ's and counted.
struct JointUncertainty {
  double centre_m = 0.0;  ///< S and T only: σ of the centre, metres
  Eigen::Vector3d centre_direction = Eigen::Vector3d::Zero();  ///< unit, world; S and T only
  std::vector<double> axes_rad;     ///< T and R: σ of each axis direction, radians; empty for S
  double line_m = 0.0;              ///< R only: σ of the axis line's position across the axis, m
  int undetermined_directions = 0;  ///< structure directions with no information at all
};

struct SkeletonJoint {
  std::string name;
  JointType type = JointType::kRigid;
  std::string parent;  ///< parent segment
  std::string child;   ///< child segment
  /// World frame at the reference configuration.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> axes;  ///< unit, one per hinge, in hinge order
  std::optional<JointErrors> error;
  int frames_used = 0;
  double solve_seconds = 0.0;
  std::vector<HingeRange> hinge_ranges;
  std::optional<JointUncertainty> uncertainty;  ///< absent for rigid joints
  /// Plain-words statements of what the motion could not determine.
  std::vector<std::string> observability;

  /// The kinematic joint (name, type, centre, axes).
  Joint joint() const { return Joint{name, type, center, axes}; }
};

/// A captured marker as the model carries it: fixed in its segment, so the model's marker follows
/// the segment's body.
struct SkeletonMarker {
  std::string label;    ///< as the marker set names it
  std::string segment;  ///< the segment it moves with
  /// Its position in the segment's body frame (world-aligned at the reference configuration,
  /// origin at Skeleton::BodyOrigin(segment)), metres.
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
  std::string site;  ///< the avatar's site: `marker_<label>` made a valid, unique name
};

struct Skeleton {
  std::string source;  ///< the capture it came from
  int reference_frame = 0;
  double reference_time_s = 0.0;
  std::vector<SegmentDef> segments;   ///< the segments it covers, parents first
  std::vector<SkeletonJoint> joints;  ///< in MJCF order (DefaultJoints() order)
  /// Where each segment's captured frame (the MJCF site `<segment>_frame`) sits in the world when
  /// every hinge is at zero: world ← segment frame. Near the segment's reference origin with
  /// identity rotation; the small offset is what synthesis found the reference frame's own noise
  /// to be. Segments absent here are placed at their joint centre by readers that need a site.
  std::map<std::string, DualQuaterniond> frame_sites;
  /// The captured markers on the model, in the order of the capture's marker set; empty for a
  /// skeleton synthesized from segment poses alone (BVH).
  std::vector<SkeletonMarker> markers;

  const SkeletonJoint* find(const std::string& name) const;
  /// Hinge names of all joints in MJCF order (the trajectory.csv columns).
  std::vector<std::string> HingeNames() const;
  int Dof() const;
  /// Where `segment`'s body frame sits in the world at the reference configuration, as the avatar
  /// places it (mjcf_export/avatar_mjcf.h): the root at its captured frame (frame_sites; without
  /// one, the mean of its child joints' centres), every other segment at the centre of the joint
  /// it hangs from.
  /// Throws std::invalid_argument for a segment not in the skeleton.
  Eigen::Vector3d BodyOrigin(const std::string& segment) const;
  /// A marker's position in the world at the reference configuration: BodyOrigin + local.
  Eigen::Vector3d MarkerReference(const SkeletonMarker& marker) const;
};

/// `marker_<label>` with every character outside [A-Za-z0-9_.-] replaced by '_', and `_2`, `_3`,
/// … appended until it differs from every name in `taken`.
std::string MarkerSiteName(const std::string& label, const std::vector<std::string>& taken);
/// Whether `site` is a name MarkerSiteName can give: `marker_` then one or more of [A-Za-z0-9_.-].
bool IsMarkerSiteName(const std::string& site);

}  // namespace humsynth::synth
