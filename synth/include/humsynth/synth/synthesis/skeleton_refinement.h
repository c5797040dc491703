#pragma once

/// Skeleton refinement: a bundle adjustment of the whole skeleton on the captured markers.
///
/// The paper's synthesis fits each joint alone, from its two segments' captured frames, each a
/// cluster fit of a few markers; where a joint's motion leaves a direction weakly determined,
/// that pair of frames is all it has (on a generated walk at 1 mm marker noise a knee's T centre
/// lands 10 mm off). Here every joint's structure, every marker's place on its segment and every
/// selected frame's pose are fitted at once to the markers themselves, through the whole
/// kinematic tree, starting from the synthesis:
/// - per S, T and R joint its centre and, for T and R, a small turn of its axis set (an S
///   joint's triad is a gauge: any orthonormal triad reaches the same poses, so it stays);
/// - per marker its world position at the reference configuration;
/// - per frame the root's rotation and translation and every hinge angle; Ceres eliminates each
///   limb's angles by the Schur complement and the roots with the sparse Cholesky factor, so the
///   cost grows linearly with the frames.
/// Rigid joints stay as they are. Each marker's distance has the marker fit's Cauchy loss. The
/// reference frame, always among those fitted, is held at the reference configuration (root and
/// angles at their start, the angles zero): the structure is where the body was then, which fixes
/// the whole body's rigid motion and each segment's turn about its joint against its angles. Weak
/// priors towards the start hold what the markers cannot fix at all (an R joint's centre along
/// its axis, its axis set's turn about the axis).

#include <humsynth/synth/model/skeleton.h>
#include <humsynth/synth/model/trajectory.h>
#include <humsynth/synth/model/world_markers.h>

#include <string>
#include <vector>

namespace humsynth::synth {

struct RefinementOptions {
  /// Frames fitted: a well-spread subset (farthest-point sampling in joint-angle space over the
  /// frames where most markers are visible), so a long capture costs no more than a short one.
  int frames = 300;
  /// Scale of the Cauchy loss on each marker's distance, metres (MarkerIkOptions' own).
  double robust_scale_m = 0.02;
  /// Weight of the pull of every structure parameter towards its start, as metres of marker
  /// distance per metre or radian: far below what any marker seen in a few frames says, enough to
  /// hold what none does.
  double prior_m_per_unit = 1e-4;
  /// Levenberg–Marquardt iterations at most, for the poses alone and then for everything; each
  /// stops earlier once a step is under a tenth of the unknowns' σ. The synthesis starts it
  /// close: 3–5 steps do at 1 mm noise, except along directions the motion barely determines (a
  /// walk's elbow axes), where LM creeps by fractions of their σ a step; soft-tissue artefact
  /// takes a few more.
  int max_iterations = 10;
  /// A joint whose every hinge's observed range (SkeletonJoint::hinge_ranges) is under this
  /// stays as the start has it: so little motion determines neither its axes (the observability
  /// statements' own 5°, joint_observability.h) nor its centre, which left free wanders off by
  /// decimetres to fit the markers' noise (a still S lumbar, 12 cm).
  double least_range_rad = 5.0 * 3.14159265358979323846 / 180.0;
  /// Joints kept as the start has them whatever their motion (by name).
  std::vector<std::string> held_joints;

  /// Throws InputError naming the bad option.
  void Validate() const;
};

/// How far refinement moved one joint (S, T and R only).
struct JointRefinement {
  std::string joint;
  JointType type = JointType::kRigid;
  /// Kept as it started: too little motion (RefinementOptions::least_range_rad), or named in
  /// RefinementOptions::held_joints.
  bool held = false;
  /// S and T: centre to centre; R: the start centre's distance from the refined axis line (where
  /// along its axis an R joint's centre lies is not observable). Metres.
  double centre_moved_m = 0.0;
  std::vector<double> axes_turned_rad;  ///< T and R, per axis; empty for S
};

struct RefinementResult {
  /// The start with its joints' centres and axes refined and every marker's `local` recomputed
  /// from its refined reference position (BodyOrigin moves with the joint centre). Frame sites,
  /// hinge ranges, fit errors and uncertainties stay the synthesis'.
  Skeleton skeleton;
  std::vector<JointRefinement> joints;  ///< skeleton.joints order, rigid ones left out
  /// Over the frames used and the markers visible there, the rms distance between the model's
  /// and the captured markers: with the start's structure (and every frame's pose fitted to the
  /// markers on it), and refined. Metres.
  double rms_before_m = 0.0;
  double rms_after_m = 0.0;
  std::vector<int> frames;  ///< capture frames used, ascending
  /// The refined root poses (trajectory.csv's, world ← root segment frame) and angles of those
  /// frames, in their order.
  Trajectory poses;
  double seconds = 0.0;
  int iterations = 0;  ///< Levenberg–Marquardt iterations, the poses' alone and then all
  /// Plain words: how far each joint moved, the marker rms before and after, markers left out.
  std::vector<std::string> messages;
};

/// Refines `start` on `markers` (captured, in the world; Skeleton::markers name which one rides
/// on which segment), with `poses` (a trajectory of the skeleton's hinges over the same frames,
/// such as synthesis' segment-frame trajectory) as every frame's starting pose. A skeleton
/// without markers, or markers with no frame to fit, comes back as it was, with a message.
/// Throws std::invalid_argument when `poses`' hinges or frame count do not match.
RefinementResult RefineSkeleton(const Skeleton& start, const WorldMarkers& markers,
                                const Trajectory& poses, const RefinementOptions& options = {});

}  // namespace humsynth::synth
