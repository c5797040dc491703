#pragma once

// The skeleton refinement's residuals: captured markers of one segment in one frame against the
// model's, D_s(f)(p_ref) − captured, with their derivatives in closed form in every unknown
// they depend on: the frame's root and hinge angles, the markers' reference positions and the
// structure (centre, and the turn of the axis set) of every joint between the root and the
// segment; and the frames the refinement fits. Tested against central differences
// (tests/synth/synthesis/skeleton_refinement_test.cc).
//
// The structure is the world at the reference configuration (docs/file-formats.md), as
// skeleton_kinematics.h states it: D_child = D_parent·Ĵ(θ), the joint's own displacement
// Ĵ(y) = R_J·(y − c) + c with R_J the product of its hinges' rotations. A joint's axes are its
// start axes turned by exp(φ), so an S triad, a T pair or an R axis stays what its type needs
// (orthonormal) at every step; the root is (exp(ω)·R0, t) with R0 its start.

#include <ceres/cost_function.h>
#include <humsynth/synth/model/skeleton.h>

#include <Eigen/Core>
#include <string_view>
#include <vector>

namespace humsynth::synth::internal {

/// Unknowns of a joint: S its centre (3); T and R its centre and the turn φ of its axes (6);
/// rigid joints have none.
int JointBlockSize(JointType type);

/// exp of a rotation vector, and the left Jacobian of SO(3) there: exp(φ + δ) ≈ exp(J_l(φ)·δ)·
/// exp(φ).
Eigen::Matrix3d RotationExp(const Eigen::Vector3d& phi);
Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi);

/// The skeleton's structure as the refinement's residuals see it: the segments (skeleton
/// order, the root first), each joint's start structure, which joints move each segment, and
/// the limbs: the hinges below each moving joint next to the root's segments (the head and neck,
/// each arm, each leg in the paper's topology), whose markers see no other hinge. A frame's
/// unknowns are its root [ω, t] and one block of angles per limb, so every marker's residual has
/// one block of angles at most: Ceres eliminates those by the Schur complement, and only the
/// root's six unknowns per frame reach the reduced system.
class RefinementModel {
 public:
  struct Link {
    int parent = -1;  ///< segment index
    int child = -1;
    JointType type = JointType::kRigid;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< start, world at the reference
    std::vector<Eigen::Vector3d> axes;                 ///< start, before the turn exp(φ)
    int first_hinge = 0;                               ///< trajectory.csv column of the first hinge
    int limb = -1;        ///< the limb its hinges are in; −1 for rigid joints above every limb
    int limb_offset = 0;  ///< where its first hinge is in the limb's block
  };

  /// Throws std::invalid_argument for a joint whose parent comes after it.
  explicit RefinementModel(const Skeleton& skeleton);

  int SegmentCount() const { return static_cast<int>(segments_.size()); }
  int HingeCount() const { return hinge_count_; }
  int JointCount() const { return static_cast<int>(links_.size()); }
  const Link& link(int joint) const { return links_[joint]; }
  /// Index of `name` among the segments, or -1.
  int SegmentIndex(std::string_view name) const;
  /// The joints with unknowns (not rigid) between the root and `segment`, root first.
  const std::vector<int>& Chain(int segment) const { return chains_[segment]; }
  int LimbCount() const { return static_cast<int>(limbs_.size()); }
  /// The trajectory.csv columns of a limb's hinges, in the order of its block.
  const std::vector<int>& LimbHinges(int limb) const { return limbs_[limb]; }
  /// The limb whose hinges move `segment`, or −1 when only the root does.
  int LimbOf(int segment) const { return segment_limbs_[segment]; }

 private:
  std::vector<std::string> segments_;
  std::vector<Link> links_;
  std::vector<std::vector<int>> chains_;
  std::vector<std::vector<int>> limbs_;
  std::vector<int> segment_limbs_;
  int hinge_count_ = 0;
};

/// The distances D_s(f)(p_ref) − captured of the markers of segment `segment` one frame sees.
/// Parameter blocks: the frame's root [ω, t] (6), the angles of the segment's limb (LimbHinges;
/// absent when LimbOf(segment) is −1), the reference positions of all the segment's `markers`
/// markers (3 each), then one block per joint of model.Chain(segment) in that order
/// (JointBlockSize). One block for all of a segment's markers gives Ceres' Schur complement a few
/// large cells per frame instead of many small ones. The refinement gives each marker a residual
/// of its own (so each has its own robust loss); its rms takes a segment's markers at once.
/// `root_start` is R0, the root's rotation the frame's ω turns. The model must outlive the
/// residual.
class SegmentMarkersResidual final : public ceres::CostFunction {
 public:
  struct Seen {
    int slot = 0;  ///< which of the segment's markers
    Eigen::Vector3d captured = Eigen::Vector3d::Zero();
  };
  static constexpr int kMostMarkers = 16;  ///< per segment

  /// `seen`: 1 to kMostMarkers markers.
  SegmentMarkersResidual(const RefinementModel& model, int segment, int markers,
                         const Eigen::Matrix3d& root_start, std::vector<Seen> seen);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const RefinementModel& model_;
  int segment_;
  int limb_;
  int markers_;
  Eigen::Matrix3d root_start_;
  std::vector<Seen> seen_;
};

/// Frames for the refinement: `first` (when it is usable; else the usable frame that sees the
/// most), then farthest-point sampling in joint-angle space (Euclidean, radians) up to `count`
/// frames among those where the start pose is known (`usable`) and at least 90 % of the most
/// markers any such frame sees are visible (or, when fewer than `count` qualify, the `count`
/// frames seeing the most); sorted. `angles` is frame-major with `hinges` values per frame.
std::vector<int> SelectRefinementFrames(const std::vector<int>& visible,
                                        const std::vector<bool>& usable,
                                        const std::vector<double>& angles, int hinges, int count,
                                        int first = -1);

}  // namespace humsynth::synth::internal
