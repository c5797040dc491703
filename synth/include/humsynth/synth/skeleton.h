#pragma once

/// The synthesized (or true) skeleton and its file, `skeleton.json` (`humsynth.skeleton/1`).
/// Structure only: per-frame angles live in a Trajectory (the Model/Data split).

#include <humsynth/synth/body_model.h>
#include <humsynth/synth/joint_models.h>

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
  /// Plain-words statements of what the motion could not determine.
  std::vector<std::string> observability;

  /// The kinematic joint (name, type, centre, axes).
  Joint joint() const { return Joint{name, type, center, axes}; }
};

struct Skeleton {
  std::string source;  ///< the capture it came from
  int reference_frame = 0;
  double reference_time_s = 0.0;
  std::vector<SegmentDef> segments;   ///< the segments it covers, parents first
  std::vector<SkeletonJoint> joints;  ///< in MJCF order (DefaultJoints() order)

  const SkeletonJoint* find(const std::string& name) const;
  /// Hinge names of all joints in MJCF order (the trajectory.csv columns).
  std::vector<std::string> hingeNames() const;
  int dof() const;
};

/// skeleton.json text (numbers round-trip).
std::string SkeletonToJson(const Skeleton& skeleton);
/// Parses skeleton.json; throws InputError naming the file and the field at fault.
Skeleton ParseSkeleton(const std::string& text, const std::string& path);
Skeleton ReadSkeleton(const std::string& path);
/// SkeletonToJson written atomically.
void WriteSkeleton(const std::string& path, const Skeleton& skeleton);

}  // namespace humsynth::synth
