#pragma once

/// One joint's design equations (the paper's Eq. (7)–(9)) solved by Levenberg–Marquardt with
/// Ceres: the structure (centre, axes) as parameter blocks and each frame's angles eliminated,
/// either as their own blocks by the Schur complement or inside the cost (variable projection;
/// see JointSynthesisOptions::solver), so the cost grows linearly with the frames.

#include <humsynth/synth/model/skeleton.h>
#include <humsynth/synth/synthesis/joint_estimate.h>

#include <string>
#include <string_view>
#include <vector>

namespace humsynth::synth {

/// A robust loss for the design equations' residuals (JointSynthesisOptions::loss).
enum class RobustLoss { kNone, kHuber, kCauchy };
/// How Ceres sees each frame's angles (JointSynthesisOptions::solver).
enum class JointSolver { kProjected, kBlocks };

/// "none", "huber", "cauchy": the words of --loss.
std::string_view RobustLossName(RobustLoss loss);
/// Inverse of RobustLossName; throws InputError naming `where` and the accepted words.
RobustLoss ParseRobustLoss(std::string_view name, std::string_view where);
/// "projected", "blocks": the words of --solver.
std::string_view JointSolverName(JointSolver solver);
/// Inverse of JointSolverName; throws InputError naming `where` and the accepted words.
JointSolver ParseJointSolver(std::string_view name, std::string_view where);

struct JointSynthesisOptions {
  /// 0 keeps the paper's metric: the 8 coefficients of J(θ) − X, unweighted. A length L > 0
  /// divides the dual (translation) part by L, so a displacement of L metres weighs like a turn
  /// of about one radian: the balance the paper notes its metric lacks.
  double translation_scale_m = 0.0;
  /// Express the motions about a point at the joint (the midpoint of the two segments'
  /// reference origins) instead of the world origin, so the metric does not depend on where the
  /// laboratory's origin is (the paper's metric is not bi-invariant).
  bool local_origin = true;
  /// None, Huber or Cauchy: a robust loss so frames with skin artefact or bad fits don't drag
  /// the structure; `loss_scale` is the residual norm where it starts to act.
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale = 0.01;
  int max_iterations = 100;
  /// Fit X = J(θ)·K with a constant offset K of the child's captured frame. The captured frames
  /// are all measured from one reference frame, so that frame's marker noise becomes a constant
  /// error of every sample's X (E_p*·X·E_c); K absorbs the child's share, which would otherwise
  /// tilt the fitted axes by degrees on small clusters. false = the paper's model X = J(θ).
  bool child_offset = true;
  /// How Ceres sees the angles. kBlocks: the paper's shape, each frame's angles a parameter
  /// block of their own, eliminated by the Schur complement, derivatives by automatic
  /// differentiation. kProjected (variable projection): Ceres sees the structure alone; each
  /// frame's angles are solved inside the cost function and their share of the Jacobian is
  /// projected out, which is the same elimination; derivatives in closed form. Both minimise the
  /// same cost; kProjected takes a fraction of the time.
  JointSolver solver = JointSolver::kProjected;

  /// Throws InputError naming the bad option.
  void Validate() const;
};

/// What the solver did, like Ceres' Summary (data, not an exception).
struct JointSolveReport {
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0.0;  ///< ½Σ|r|² where the fit of all samples started (past a subset's fit)
  /// ½Σ|r|² at the solution; after a last Gauss–Newton step with predicted angles, the cost its
  /// model predicts (checked on a subset to within half the decrease it promised).
  double final_cost = 0.0;
  double seconds = 0.0;
  std::string message;
};

struct JointSolution {
  Joint joint;                 ///< world frame at the reference configuration
  std::vector<int> frames;     ///< capture frame of each sample
  std::vector<double> angles;  ///< sample-major, joint.Dof() per sample, continuous
  JointErrors errors;          ///< over the samples, with position at the child segment's origin
  std::vector<HingeRange> ranges;
  JointSolveReport report;
  /// K of JointSynthesisOptions::child_offset, world at the reference configuration: the model
  /// of the samples is J(θ)·K (identity without the option and for rigid joints).
  DualQuaterniond child_offset = DualQuaterniond::Identity();
  double gimbal_margin_rad = 0.0;  ///< S joints: 90° minus the largest |θ2| seen
  /// From the Jacobian at the solution (see JointUncertainty); zero for rigid joints and when
  /// there are no more residuals than parameters.
  JointUncertainty uncertainty;
};

/// Solves joint `name` of `type` from its segments' relative motion, starting from `initial`
/// (EstimateJoint), and measures the solution's uncertainty. A rigid joint returns at once with
/// its errors measured. An R joint's reported centre is the point of its axis nearest the
/// midpoint of the two segments' reference origins (where along the axis is never observable).
JointSolution SolveJoint(const std::string& name, JointType type, const JointMotion& motion,
                         const JointEstimate& initial, const JointSynthesisOptions& options = {});

/// The observed range of each of `joint`'s hinges over `angles` (sample-major), from the
/// reference configuration (0) out.
std::vector<HingeRange> ObservedRanges(const Joint& joint, const std::vector<double>& angles);

/// The three errors of a joint model against its data, sample by sample, summarised; position
/// errors are measured at `point` (world, reference configuration). The model is J(θ)·offset.
JointErrors MeasureJointErrors(const Joint& joint, const std::vector<double>& angles,
                               const std::vector<DualQuaterniond>& relative,
                               const Eigen::Vector3d& point,
                               const DualQuaterniond& offset = DualQuaterniond::Identity());

}  // namespace humsynth::synth
