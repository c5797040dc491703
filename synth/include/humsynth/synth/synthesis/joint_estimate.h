#pragma once

/// Closed-form first estimates of a joint's structure from the relative motions of its two
/// segments: the centre of rotation for S and T joints, the axis of
/// rotation for R joints, the two axes of a T joint, and the angles of each frame given the
/// structure. They start Levenberg–Marquardt near the answer and are the baseline it must beat.

#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/joint_models.h>
#include <humsynth/synth/model/segment_frames.h>

#include <array>
#include <string>
#include <vector>

namespace humsynth::synth {

/// The motion of a child segment relative to its parent in the frames where both are tracked:
/// X^i = P_parent^i* · P_child^i with P_s^i = pose_s(i)·pose_s(ref)⁻¹, the right-hand side of the
/// paper's Eq. (8)–(9), in the world frame at the reference configuration.
struct JointMotion {
  std::vector<int> frames;  ///< capture frame of each sample
  std::vector<DualQuaterniond> relative;
  Eigen::Vector3d parent_origin = Eigen::Vector3d::Zero();  ///< segment origins at the reference
  Eigen::Vector3d child_origin = Eigen::Vector3d::Zero();
  /// The capture frame of the reference configuration (its sample, if any, is X = I by
  /// definition, not a measurement); −1 when unknown.
  int reference_frame = -1;
};

/// Empty when `motion` holds enough samples (3) to solve joint `name` between `parent` and
/// `child`; otherwise the plain-words message saying why the joint is left out.
std::string TooFewSamplesMessage(const std::string& name, const std::string& parent,
                                 const std::string& child, const JointMotion& motion);

/// Throws std::invalid_argument when either segment is missing from `frames`.
JointMotion RelativeJointMotion(const SegmentFrames& frames, const std::string& parent,
                                const std::string& child);

/// The point c that the motions rotate about: least squares on the dual parts, d = c × v, of the
/// relative motions (v = sin(θ/2)·axis). Directions the motion leaves undetermined (the axis of a
/// hinge) are filled from `prior` (the point nearest to it is returned).
Eigen::Vector3d EstimateCentre(const std::vector<DualQuaterniond>& relative,
                               const Eigen::Vector3d& prior);

/// The dominant rotation axis of the motions (principal direction of their rotation vectors),
/// signed so that the mean angle about it is positive.
Eigen::Vector3d EstimateRevoluteAxis(const std::vector<DualQuaterniond>& relative);

/// The two axes of a universal joint: g1 fixed in the parent and g2 fixed in the child, so that
/// g1 · (R^i·g2) = 0 in every frame: the null vector of a 9x9 linear least-squares problem in
/// G = g1·g2ᵀ, split by its SVD. Returns perpendicular unit vectors.
std::array<Eigen::Vector3d, 2> EstimateUniversalAxes(const std::vector<DualQuaterniond>& relative);

/// A right-handed orthonormal triad for an S joint that keeps the middle hinge angle of every
/// observed rotation as far from ±90° (gimbal lock) as candidate frames allow. `margin_rad` gets
/// 90° minus the largest |θ2| observed with it.
std::vector<Eigen::Vector3d> ChooseSphericalTriad(const std::vector<DualQuaterniond>& relative,
                                                  double* margin_rad = nullptr);

/// Hinge angles that reproduce rotation `r` best for `joint`'s type and axes: exact Euler
/// decompositions for S (intrinsic g1-g2-g3) and T (g1 then g2, exact when r is reachable), the
/// angle about g for R. Written to `angles` (joint.Dof() values).
void EstimateAngles(const Joint& joint, const Eigen::Quaterniond& r, double* angles);

/// A first estimate of a whole joint of `type` from its relative motions, with the angles of
/// every sample (sample-major, dof per sample).
struct JointEstimate {
  Joint joint;
  std::vector<double> angles;
  double gimbal_margin_rad = 0.0;  ///< S joints only
};
/// `structure_samples` > 0 finds the structure (centre, axes) from at most that many samples,
/// evenly spread: a start that LM refines needs no more, and on long clips it is most of the
/// estimate's cost. 0 uses every sample (up to 4,000), as the closed form on its own does.
JointEstimate EstimateJoint(const std::string& name, JointType type, const JointMotion& motion,
                            std::size_t structure_samples = 0);

}  // namespace humsynth::synth
