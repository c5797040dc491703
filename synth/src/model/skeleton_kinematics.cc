#include <humsynth/synth/model/skeleton_kinematics.h>

#include <stdexcept>

namespace humsynth::synth {

RigidMotion RigidMotion::From(const DualQuaterniond& q) {
  RigidMotion m;
  m.rotation = q.rotation().toRotationMatrix();
  m.translation = q.translation();
  return m;
}

DualQuaterniond RigidMotion::ToDualQuaternion() const {
  return DualQuaterniond::FromRotationTranslation(Eigen::Quaterniond(rotation).normalized(),
                                                  translation);
}

SkeletonKinematics::SkeletonKinematics(const Skeleton& skeleton) {
  for (const SegmentDef& s : skeleton.segments) segments_.push_back(s.name);
  if (segments_.empty()) throw std::invalid_argument("SkeletonKinematics: no segments");
  moving_.assign(segments_.size(), {});
  for (const SkeletonJoint& joint : skeleton.joints) {
    joint.joint().Validate(1e-6);
    JointLink link;
    link.parent = SegmentIndex(joint.parent);
    link.child = SegmentIndex(joint.child);
    if (link.parent < 0 || link.child < 0) {
      throw std::invalid_argument("SkeletonKinematics: joint " + joint.name +
                                  " joins a segment the skeleton does not list");
    }
    bool parent_placed = link.parent == 0;
    for (const JointLink& before : joints_) parent_placed = parent_placed || before.child == link.parent;
    if (!parent_placed) {
      throw std::invalid_argument("SkeletonKinematics: joint " + joint.name +
                                  " comes before the joint that places its parent segment");
    }
    link.center = joint.center;
    link.axes = joint.axes;
    link.first_hinge = hinge_count_;
    hinge_count_ += static_cast<int>(joint.axes.size());
    moving_[link.child] = moving_[link.parent];
    for (int k = 0; k < static_cast<int>(link.axes.size()); ++k) {
      moving_[link.child].push_back(link.first_hinge + k);
    }
    joints_.push_back(std::move(link));
  }
  const auto site = skeleton.frame_sites.find(segments_.front());
  if (site != skeleton.frame_sites.end()) root_site_ = site->second;
}

int SkeletonKinematics::SegmentIndex(std::string_view name) const {
  for (std::size_t s = 0; s < segments_.size(); ++s) {
    if (segments_[s] == name) return static_cast<int>(s);
  }
  return -1;
}

RigidMotion SkeletonKinematics::RootDisplacement(const DualQuaterniond& root_pose) const {
  return RigidMotion::From(root_pose * root_site_.conjugate());
}

DualQuaterniond SkeletonKinematics::RootPose(const RigidMotion& displacement) const {
  return displacement.ToDualQuaternion() * root_site_;
}

void SkeletonKinematics::Pose(const RigidMotion& root, const double* angles,
                              KinematicState& state) const {
  state.segments.resize(segments_.size());
  state.hinge_axes.resize(hinge_count_);
  state.hinge_points.resize(hinge_count_);
  state.segments[0] = root;
  for (const JointLink& link : joints_) {
    const RigidMotion& parent = state.segments[link.parent];
    const Eigen::Vector3d centre = parent(link.center);
    // The hinges act nearest the parent first (Ĵ = Ĝ1·Ĝ2·…), so hinge k's line is the parent's
    // motion after the hinges before it; all of them pass through the centre.
    Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
    for (std::size_t k = 0; k < link.axes.size(); ++k) {
      const int h = link.first_hinge + static_cast<int>(k);
      state.hinge_axes[h] = parent.rotation * (turn * link.axes[k]);
      state.hinge_points[h] = centre;
      turn = turn * Eigen::AngleAxisd(angles[h], link.axes[k]).toRotationMatrix();
    }
    RigidMotion& child = state.segments[link.child];
    child.rotation = parent.rotation * turn;
    child.translation = parent.rotation * (link.center - turn * link.center) + parent.translation;
  }
}

void SkeletonKinematics::PointJacobian(const KinematicState& state, int segment,
                                       const Eigen::Vector3d& p, const Eigen::Vector3d& pivot,
                                       Eigen::Ref<Eigen::MatrixXd> jacobian) const {
  jacobian.setZero();
  jacobian.leftCols<3>().setIdentity();
  const Eigen::Vector3d r = p - pivot;
  // ω × r = −[r]× ω
  jacobian.block<3, 3>(0, 3) << 0, r.z(), -r.y(), -r.z(), 0, r.x(), r.y(), -r.x(), 0;
  for (int h : moving_[segment]) {
    jacobian.col(6 + h) = state.hinge_axes[h].cross(p - state.hinge_points[h]);
  }
}

RigidMotion SkeletonKinematics::StepRoot(const RigidMotion& root,
                                         const Eigen::Vector3d& translation,
                                         const Eigen::Vector3d& rotation,
                                         const Eigen::Vector3d& pivot) {
  const double angle = rotation.norm();
  const Eigen::Matrix3d turn =
      angle > 0 ? Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix()
                : Eigen::Matrix3d::Identity();
  RigidMotion out;
  out.rotation = turn * root.rotation;
  out.translation = turn * (root.translation - pivot) + pivot + translation;
  return out;
}

}  // namespace humsynth::synth
