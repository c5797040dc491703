#pragma once

/// Forward kinematics of a skeleton with its structure fixed, and the derivatives of points that
/// its segments carry: what the marker fit and the skeleton refinement solve with.
///
/// Joint centres and axes are world coordinates at the reference configuration
/// (docs/file-formats.md), so each segment's pose is a displacement from there, the paper's
/// Eq. (3) and (6): D_child = D_parent·Ĵ(θ), with D_root the root body's displacement. A point
/// fixed to segment s is at D_s(p_ref), p_ref its world position at the reference. Rotation
/// matrices rather than dual quaternions: a marker fit evaluates this for every marker of every
/// frame several times, and a point transform by a matrix is the cheaper of the two.

#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/skeleton.h>

#include <string>
#include <string_view>
#include <vector>

namespace humsynth::synth {

/// x ↦ rotation·x + translation.
struct RigidMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return rotation * x + translation; }
  static RigidMotion From(const DualQuaterniond& q);
  DualQuaterniond ToDualQuaternion() const;
};

/// The skeleton at one configuration.
struct KinematicState {
  std::vector<RigidMotion> segments;        ///< displacement from the reference, per segment
  std::vector<Eigen::Vector3d> hinge_axes;  ///< per hinge (trajectory column): unit, world
  std::vector<Eigen::Vector3d> hinge_points;  ///< per hinge: a point of its line (the centre)
};

class SkeletonKinematics {
 public:
  /// Copies the structure: the segments (skeleton.segments order, the root first), the joints
  /// between them and the root's captured frame. Throws std::invalid_argument for a joint whose
  /// parent comes after it or whose axes do not fit its type.
  explicit SkeletonKinematics(const Skeleton& skeleton);

  int SegmentCount() const { return static_cast<int>(segments_.size()); }
  /// skeleton.Dof(): the hinges in trajectory.csv's column order.
  int HingeCount() const { return hinge_count_; }
  const std::vector<std::string>& SegmentNames() const { return segments_; }
  /// Index of `name` in SegmentNames(), or -1.
  int SegmentIndex(std::string_view name) const;
  /// The hinges whose motion moves `segment`, from the root outwards.
  const std::vector<int>& HingesMoving(int segment) const { return moving_[segment]; }

  /// The root body's displacement for trajectory.csv's root pose (world ← root segment frame):
  /// root_pose · frame_site⁻¹, the site being the root segment frame at the reference.
  RigidMotion RootDisplacement(const DualQuaterniond& root_pose) const;
  /// The inverse of RootDisplacement: the root pose trajectory.csv holds.
  DualQuaterniond RootPose(const RigidMotion& displacement) const;

  /// Every segment's displacement and every hinge's world line at `angles` (HingeCount values,
  /// radians from the reference) with the root displaced by `root`. `state` is resized as needed
  /// and may be reused across calls.
  void Pose(const RigidMotion& root, const double* angles, KinematicState& state) const;

  /// d p / d(parameters) for a world point `p` carried by `segment` at `state`, as a 3 × (6 +
  /// HingeCount) matrix: columns 0–2 a translation of the root, 3–5 a small rotation ω of the root
  /// about the world point `pivot` (δp = ω × (p − pivot)), then one column per hinge (zero for
  /// hinges that do not move `segment`).
  void PointJacobian(const KinematicState& state, int segment, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& pivot, Eigen::Ref<Eigen::MatrixXd> jacobian) const;

  /// The root moved by a step in the tangent of PointJacobian: a translation δt and a rotation ω
  /// about `pivot`, applied after `root`.
  static RigidMotion StepRoot(const RigidMotion& root, const Eigen::Vector3d& translation,
                              const Eigen::Vector3d& rotation, const Eigen::Vector3d& pivot);

 private:
  struct JointLink {
    int parent = -1;
    int child = -1;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> axes;
    int first_hinge = 0;
  };
  std::vector<std::string> segments_;
  std::vector<JointLink> joints_;  // parents first
  std::vector<std::vector<int>> moving_;
  int hinge_count_ = 0;
  DualQuaterniond root_site_ = DualQuaterniond::Identity();
};

}  // namespace humsynth::synth
