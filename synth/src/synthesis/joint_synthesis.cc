#include <ceres/ceres.h>
#include <ceres/line_manifold.h>
#include <ceres/rotation.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/synthesis/joint_ik.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>

#include "synthesis/internal/child_offset.h"
#include "synthesis/internal/convergence_callback.h"
#include "synthesis/internal/gauss_newton_step.h"
#include "synthesis/internal/joint_uncertainty.h"
#include "synthesis/internal/projected_samples_cost.h"
#include "synthesis/internal/sample_block_cost.h"
#include "synthesis/internal/sample_subset.h"

namespace humsynth::synth {
namespace {

using internal::ConvergenceCallback;
using internal::GaussNewtonStep;
using internal::Offset;
using internal::OffsetManifold;
using internal::OffsetRotation;
using internal::ProjectedSamplesCost;
using internal::SampleBlock;

using Clock = std::chrono::steady_clock;

// After the step that ends a fit, if it moved no structure parameter by more than
// kPredictedStep (m or rad), the samples' angles are taken from their first-order prediction
// where it moves them by at most kPredictedMove (rad), and solved where it moves them more.
// What the prediction leaves is ~1 % of the move (the Gauss–Newton response leaves out r·∂²r)
// plus a term second order in the step, which a hinge's angle carries alone when its axis
// tilts (the first-order change is zero there); below these bounds both stay far under one
// frame's noise in its angles (see docs/synthesis-measurements.md).
constexpr double kPredictedMove = 1e-4;
constexpr double kPredictedStep = 5e-4;
constexpr double kNever = std::numeric_limits<double>::infinity();  // (predict, solve none)

std::unique_ptr<ceres::LossFunction> MakeLoss(const JointSynthesisOptions& options) {
  if (options.loss == RobustLoss::kHuber) {
    return std::make_unique<ceres::HuberLoss>(options.loss_scale);
  }
  if (options.loss == RobustLoss::kCauchy) {
    return std::make_unique<ceres::CauchyLoss>(options.loss_scale);
  }
  return nullptr;
}

ceres::Problem::Options ProblemOptions() {
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

// One joint's fit about a point at the joint: the structure's parameter blocks, the samples and
// the Ceres problem over them. The problem and the samples' costs point into it, so it stays
// where it is built.
struct JointFit {
  JointFit(JointType type, const JointMotion& motion, const JointEstimate& initial,
           const JointSynthesisOptions& options, double* angles);
  JointFit(const JointFit&) = delete;
  JointFit& operator=(const JointFit&) = delete;

  // Unit axes on their manifolds; the paper's model holds the offset at zero.
  void Constrain(ceres::Problem& p) {
    if (type == JointType::kUniversal) p.SetManifold(rotation, new ceres::QuaternionManifold);
    if (type == JointType::kRevolute) p.SetManifold(line, new ceres::LineManifold<3>);
    if (!options.child_offset) {
      p.SetParameterBlockConstant(projected ? used_offset : offset);
    } else if (!projected) {
      p.SetManifold(offset, OffsetManifold(type));
    }
  }

  // ν of `count` samples: residuals less the angles and the structure's free tangent
  // parameters. (A robust loss's cost is no residual variance: bad frames would make σ look
  // large and end the fit early, so it is left to Ceres' tolerances.)
  double Redundancy(std::size_t count) const {
    return loss ? 0.0 : 8.0 * count - static_cast<double>(count) * dof - structure_parameters;
  }

  // The Gauss–Newton step `costs` say from where `p`'s blocks are (ConvergenceCallback).
  std::function<double()> NewtonStep(const ceres::Problem& p,
                                     std::vector<ProjectedSamplesCost*> costs) const {
    return [&p, this, costs] { return GaussNewtonStep(p, projected_blocks, block_sizes, costs); };
  }

  // Brings every sample's angles to where the projected blocks are, and sums |r|².
  bool SolveAngles(double* squares) const {
    *squares = 0.0;
    for (const ProjectedSamplesCost* cost : projected_costs) {
      double own = 0.0;
      if (!cost->SolveAnglesAt(projected_blocks.data(), &own)) return false;
      *squares += own;
    }
    return true;
  }

  const JointType type;
  const int dof;
  const JointSynthesisOptions& options;
  const bool projected;
  const std::size_t residuals;  // 8 a captured sample
  double* const angles;         // sample-major, dof per captured sample

  // The local frame: X' = T(−o)·X·T(o), centre c' = c − o.
  Eigen::Vector3d o;
  DualQuaterniond to_local, from_local;
  double dual_weight;

  ceres::Problem::Options problem_options = ProblemOptions();
  ceres::Problem problem{problem_options};
  std::unique_ptr<ceres::LossFunction> loss;
  // Without a loss, samples share a cost function that hands Ceres their combined Gauss–Newton
  // information (ProjectedSamplesCost, compressed), and it keeps that information of the point
  // Ceres stands on, so the step from there is known without a pass.
  bool compressed;

  // The structure's blocks. K: the child's offset in local coordinates (rotation vector,
  // translation), held at zero when the options ask for the paper's model X = J(θ).
  Eigen::Vector3d centre;
  double rotation[4] = {1, 0, 0, 0};
  double line[6];
  double offset[6] = {0, 0, 0, 0, 0, 0};
  std::array<Eigen::Vector3d, 2> across;
  // The projected problem's offset holds only the parameters it uses, so it needs no manifold
  // (whose Jacobian Ceres would multiply into every block's).
  double used_offset[6] = {0, 0, 0, 0, 0, 0};
  std::vector<double*> structure_blocks;  // the offset with all six parameters
  std::vector<double*> projected_blocks;  // in internal::StructureBlockSizes order
  std::vector<int> block_sizes;
  double structure_parameters = 0;  // free tangent parameters (CountStructureParameters)

  internal::ProjectedSamples projection;
  // Every sample's cost of --solver blocks, and the uncertainty at the solution, share the
  // structure's preparation.
  std::shared_ptr<internal::SharedStructure> shared_structure;
  std::vector<SampleBlock> samples;
  // With enough samples, the fit of all has two costs, an even subset fitted first and the rest
  // (FitSubset), so the subset's last evaluation, where the fit of all starts, is not made again.
  internal::ProjectedSamples subset, rest;
  std::vector<ProjectedSamplesCost*> projected_costs;  // (owned by `problem`)
  ProjectedSamplesCost* subset_cost = nullptr;
};

JointFit::JointFit(JointType type, const JointMotion& motion, const JointEstimate& initial,
                   const JointSynthesisOptions& options, double* angles)
    : type(type),
      dof(DegreesOfFreedom(type)),
      options(options),
      projected(options.solver == JointSolver::kProjected),
      residuals(8 * motion.relative.size()),
      angles(angles) {
  o = options.local_origin ? Eigen::Vector3d(0.5 * (motion.parent_origin + motion.child_origin))
                           : Eigen::Vector3d::Zero();
  to_local = DualQuaterniond::FromTranslation(-o);
  from_local = DualQuaterniond::FromTranslation(o);
  dual_weight = options.translation_scale_m > 0 ? 1.0 / options.translation_scale_m : 1.0;
  loss = MakeLoss(options);
  compressed = projected && !loss;

  centre = initial.joint.center - o;
  const double start_line[6] = {centre.x(), centre.y(), centre.z(), 0, 0, 0};
  std::copy(start_line, start_line + 6, line);
  if (type == JointType::kRevolute) {
    for (int k = 0; k < 3; ++k) line[3 + k] = initial.joint.axes[0][k];
    across[0] = initial.joint.axes[0].unitOrthogonal();
    across[1] = initial.joint.axes[0].cross(across[0]);
  }
  projection.fixed.type = type;
  projection.fixed.dual_weight = dual_weight;
  projection.fixed.across = across;
  for (std::size_t k = 0; k < initial.joint.axes.size() && k < 3; ++k) {
    projection.fixed.axes[k] = initial.joint.axes[k];
  }
  projection.angles = angles;
  switch (type) {
    case JointType::kSpherical:
      structure_blocks = {centre.data(), offset};
      break;
    case JointType::kUniversal:
      structure_blocks = {centre.data(), rotation, offset};
      break;
    case JointType::kRevolute:
      structure_blocks = {line, offset};
      break;
    case JointType::kRigid:
      break;
  }
  shared_structure = std::make_shared<internal::SharedStructure>(projection.fixed);
  projected_blocks = structure_blocks;
  if (!projected_blocks.empty()) projected_blocks.back() = used_offset;
  block_sizes = internal::StructureBlockSizes(type);
}

// Every sample in local coordinates, signed like the starting model, for the projected costs
// or as a block of its own.
void AddSamples(const JointMotion& motion, const Joint& initial, JointFit* fit) {
  Joint local = initial;  // the starting model, about the local origin
  local.center -= fit->o;
  const std::size_t n = motion.relative.size();
  fit->samples.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    // T(−o)·X·T(o) = (q, d + (0, q_v × o)), without the two products.
    const DualQuaterniond& captured = motion.relative[i];
    const Eigen::Vector3d shift = captured.real().vec().cross(fit->o);
    DualQuaterniond x(
        captured.real(),
        Eigen::Quaterniond(captured.dual().w(), captured.dual().x() + shift.x(),
                           captured.dual().y() + shift.y(), captured.dual().z() + shift.z()));
    // J(θ + 2π) = −J(θ): match the data's sign to the starting model so that each frame's
    // angles stay on the branch they start on.
    double* theta = &fit->angles[i * fit->dof];
    const DualQuaterniond start_model = local.Displacement(theta);
    if (start_model.vector8().dot(x.vector8()) < 0) x = -x;
    // With the offset model the reference sample, X = I by definition, is the one sample
    // without the reference frame's error, so it would pull the fit; its angles follow later
    // (SolveReferenceAngles).
    if (fit->options.child_offset && motion.frames[i] == motion.reference_frame) continue;
    fit->samples.push_back({theta, x});
    if (fit->projected) {
      fit->projection.data.push_back(x.vector8());
      fit->projection.angle_offset.push_back(i * fit->dof);
      continue;
    }
    std::vector<double*> blocks = fit->structure_blocks;
    blocks.push_back(theta);
    fit->problem.AddResidualBlock(new internal::SampleBlockCost(fit->shared_structure, x.vector8()),
                                  fit->loss.get(), blocks);
  }
}

// The projected solver's costs: with no loss and enough samples, the even subset and the rest;
// else one compressed cost of all samples, or, as a robust loss must see each sample's residual
// alone, a block per sample.
void AddProjectedCosts(JointFit* fit) {
  if (!fit->projected) return;
  if (fit->compressed && internal::SplitEvenSubset(fit->projection, &fit->subset, &fit->rest)) {
    for (internal::ProjectedSamples* part : {&fit->subset, &fit->rest}) {
      fit->projected_costs.push_back(new ProjectedSamplesCost(part, 0, part->data.size(), true));
      fit->problem.AddResidualBlock(fit->projected_costs.back(), nullptr, fit->projected_blocks);
    }
    fit->subset_cost = fit->projected_costs.front();
    return;
  }
  const std::size_t count = fit->projection.data.size();
  const std::size_t run = fit->loss ? 1 : std::max<std::size_t>(count, 1);
  for (std::size_t begin = 0; begin < count; begin += run) {
    fit->projected_costs.push_back(new ProjectedSamplesCost(
        &fit->projection, begin, std::min(count, begin + run), !fit->loss));
    fit->problem.AddResidualBlock(fit->projected_costs.back(), fit->loss.get(),
                                  fit->projected_blocks);
  }
}

// ν's share of the structure: the problem's own count of its free tangent parameters (a
// constant block has none, a manifold its tangent size).
void CountStructureParameters(JointFit* fit) {
  for (const double* block : fit->projected ? fit->projected_blocks : fit->structure_blocks) {
    if (!fit->problem.HasParameterBlock(block) || fit->problem.IsParameterBlockConstant(block)) {
      continue;
    }
    fit->structure_parameters += fit->problem.ParameterBlockTangentSize(block);
  }
}

ceres::Solver::Options SolverOptions(const JointFit& fit) {
  ceres::Solver::Options solver;
  // The blocks' angles are eliminated frame by frame by the Schur complement; the projected
  // problem has the structure alone, a handful of parameters.
  solver.linear_solver_type = fit.projected ? ceres::DENSE_NORMAL_CHOLESKY : ceres::DENSE_SCHUR;
  solver.max_num_iterations = fit.options.max_iterations;
  solver.function_tolerance = 1e-9;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-9;
  solver.num_threads = 1;
  // HUMSYNTH_LM_TRACE=1 in the environment prints Ceres' per-iteration table (for diagnosis).
  solver.logging_type =
      std::getenv("HUMSYNTH_LM_TRACE") ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  solver.minimizer_progress_to_stdout = std::getenv("HUMSYNTH_LM_TRACE") != nullptr;
  // (The compressed costs' information is of the parameter blocks, so they are kept current.)
  solver.update_state_every_iteration = fit.compressed;
  return solver;
}

// Most of the way on the subset alone: its optimum is a few of the structure's σ from the
// optimum of all, close enough that one Gauss–Newton step over all samples, at the rate of
// convergence the subset's own steps measure, lands within 0.1σ (ConvergenceCallback). So
// every sample is solved once, with derivatives, instead of three or four times. Adds the
// subset's iterations and gives the rate it hands over.
double FitSubset(JointFit& fit, const ceres::Solver::Options& solver,
                 ceres::Solver::Summary* summary, int* iterations) {
  // (The cost is `fit.problem`'s; this problem only borrows it.)
  ceres::Problem::Options borrowing = fit.problem_options;
  borrowing.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem first(borrowing);
  first.AddResidualBlock(fit.subset_cost, nullptr, fit.projected_blocks);
  fit.Constrain(first);
  ceres::Solver::Options on_subset = solver;
  // The fit of all then starts (δ/σ)² ≈ p·(n/m − 1) from its optimum (m of n samples, p
  // parameters: the subset's estimate scatters about the one of all by σ²·(n/m − 1) in each),
  // and can end in one step only if the rate handed over is known to be small enough for
  // that step, so the subset goes on until it is. (A rate measured far from the optimum
  // carries the quadratic term too, and drops nearer it: see docs/synthesis-measurements.md.)
  const double next_step =
      fit.structure_parameters *
      (static_cast<double>(fit.samples.size()) / static_cast<double>(fit.subset.data.size()) - 1);
  ConvergenceCallback subset_converged(
      8 * fit.subset.data.size(), fit.Redundancy(fit.subset.data.size()),
      fit.NewtonStep(first, {fit.subset_cost}), std::numeric_limits<double>::quiet_NaN(),
      /*may_take_step=*/true, next_step);
  on_subset.callbacks = {&subset_converged};
  ceres::Solve(on_subset, &first, summary);
  *iterations += static_cast<int>(summary->iterations.size()) - 1;
  return subset_converged.rate();
}

bool Converged(const ceres::Solver::Summary& summary) {
  return summary.termination_type == ceres::CONVERGENCE ||
         summary.termination_type == ceres::USER_SUCCESS;
}

// The unchecked Gauss–Newton step that ends a projected fit, and its check.
struct FinalStep {
  std::vector<double> before;  // the blocks where it starts
  bool predict = false;        // checked on the subset, every other sample's angles predicted
  bool solved = false;         // every sample's angles are at the blocks
  bool accepted = false;
  double squares = 0.0;  // Σ|r|² at the blocks
};

// Takes the step from where the fit ended (cost `final_cost`) and makes the check Ceres would
// have made: the step must bring at least half the decrease Gauss–Newton promised, that is,
// the quadratic model may be off by at most half of it.
FinalStep TakeFinalStep(JointFit& fit, double final_cost) {
  FinalStep step;
  step.before = internal::Flatten(fit.projected_blocks.data(), fit.block_sizes);
  // The subset's Gauss–Newton information where the step starts, if it is there.
  Eigen::MatrixXd subset_root;
  Eigen::VectorXd subset_residual;
  const bool subset_known =
      fit.subset_cost && fit.subset_cost->LastInformationAt(fit.projected_blocks.data(),
                                                            &subset_root, &subset_residual);
  const double promised = GaussNewtonStep(fit.problem, fit.projected_blocks, fit.block_sizes,
                                          fit.projected_costs, /*take=*/true);
  // How far the step moved the structure, parameter by parameter (m or rad).
  const std::vector<double> after = internal::Flatten(fit.projected_blocks.data(), fit.block_sizes);
  const Eigen::VectorXd change =
      Eigen::Map<const Eigen::VectorXd>(after.data(), after.size()) -
      Eigen::Map<const Eigen::VectorXd>(step.before.data(), step.before.size());
  step.predict =
      subset_known && promised >= 0 && change.lpNorm<Eigen::Infinity>() <= kPredictedStep;
  if (step.predict) {
    // Checked on the subset (200–400 samples, not all): every sample's angles move to their
    // first-order prediction, the subset's are solved afresh, and their |r|² must be what
    // the subset's own model at the start predicts, to within the subset's share of that
    // half.
    const double predicted = (subset_residual + subset_root * change).squaredNorm();
    double actual = 0.0;
    step.solved = true;
    for (const ProjectedSamplesCost* cost : fit.projected_costs) {
      const double solve_past = cost == fit.subset_cost ? kNever : kPredictedMove;
      step.solved =
          step.solved && cost->PredictAnglesAt(fit.projected_blocks.data(), solve_past) >= 0;
    }
    step.solved =
        step.solved && fit.subset_cost->SolveAnglesAt(fit.projected_blocks.data(), &actual);
    const double share = static_cast<double>(fit.subset.data.size()) / fit.samples.size();
    step.accepted = step.solved && std::abs(actual - predicted) <= 0.5 * promised * share;
    step.squares = 2 * final_cost - promised;
  } else {
    // A larger step, or no subset: the final angles' pass over all samples is the check.
    step.solved = promised >= 0 && fit.SolveAngles(&step.squares);
    step.accepted = step.solved && 2 * final_cost - step.squares >= 0.5 * promised;
  }
  return step;
}

// Ends a projected fit: the step Ceres' fit ended with still to take (`take_step`), checked;
// else, or if the check fails, LM going on from the better point, taking no unchecked step.
// Then every sample's angles at the blocks, the cost there, and the offset's six parameters.
void FinishProjected(JointFit& fit, bool take_step, double rate, ceres::Solver::Options* solver,
                     ceres::Solver::Summary* summary, JointSolveReport* report) {
  // Ceres' last evaluation may have been a step it rejected, or the structure takes a step
  // of its own here: every sample's angles are brought to where the blocks are.
  double squares = 0.0;
  bool solved = false;
  if (take_step) {
    FinalStep step = TakeFinalStep(fit, summary->final_cost);
    if (step.accepted) {
      ++report->iterations;
      report->message += "; ended by one Gauss–Newton step within 0.1σ of the optimum";
      if (solver->minimizer_progress_to_stdout) std::printf("%s\n", report->message.c_str());
    } else {
      // Back to where the step started unless the step is known to have lowered the cost
      // (the subset's check cannot say: the step is meant to raise the subset's own).
      if (step.predict || !step.solved || step.squares > 2 * summary->final_cost) {
        internal::Unflatten(step.before, fit.block_sizes, fit.projected_blocks.data());
      }
      ConvergenceCallback checked(fit.residuals, fit.Redundancy(fit.samples.size()),
                                  fit.NewtonStep(fit.problem, fit.projected_costs), rate,
                                  /*may_take_step=*/false);
      solver->callbacks = {&checked};
      ceres::Solve(*solver, &fit.problem, summary);
      report->converged = Converged(*summary);
      report->iterations += static_cast<int>(summary->iterations.size()) - 1;
      report->message = summary->message;
      step.solved = false;
    }
    solved = step.solved;
    squares = step.squares;
  }
  if (!solved && !fit.SolveAngles(&squares)) {
    report->converged = false;
    report->message += "; a frame's angles could not be solved at the final structure";
  }
  if (!fit.loss) report->final_cost = 0.5 * squares;
  internal::JointParameters at_solution = fit.projection.fixed;
  internal::BindParameters(fit.projected_blocks.data(), &at_solution);
  std::copy(at_solution.offset, at_solution.offset + 6, fit.offset);
}

// Levenberg–Marquardt on the structure: the subset first when there is one, then all samples,
// and for the projected solver its ending (FinishProjected).
void FitStructure(JointFit& fit, JointSolveReport* report) {
  ceres::Solver::Options solver = SolverOptions(fit);
  ceres::Solver::Summary summary;
  int iterations = 0;
  double rate = std::numeric_limits<double>::quiet_NaN();
  if (fit.subset_cost) rate = FitSubset(fit, solver, &summary, &iterations);
  ConvergenceCallback converged(
      fit.residuals, fit.Redundancy(fit.samples.size()),
      fit.compressed ? fit.NewtonStep(fit.problem, fit.projected_costs) : std::function<double()>(),
      rate);
  solver.callbacks.push_back(&converged);
  ceres::Solve(solver, &fit.problem, &summary);

  report->converged = Converged(summary);
  report->iterations = iterations + static_cast<int>(summary.iterations.size()) - 1;
  report->initial_cost = summary.initial_cost;
  report->final_cost = summary.final_cost;
  report->message = summary.message;
  if (fit.projected) FinishProjected(fit, converged.take_step(), rate, &solver, &summary, report);
}

// The fitted structure in the world frame.
void StoreStructure(const JointFit& fit, const Joint& initial, const JointMotion& motion,
                    Joint* joint) {
  switch (fit.type) {
    case JointType::kSpherical:
      joint->center = fit.centre + fit.o;
      break;
    case JointType::kUniversal: {
      joint->center = fit.centre + fit.o;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector3d g;
        ceres::UnitQuaternionRotatePoint(fit.rotation, initial.axes[k].data(), g.data());
        joint->axes[k] = g.normalized();
      }
      // Keep them exactly perpendicular after the rounding of the rotation.
      joint->axes[1] =
          (joint->axes[1] - joint->axes[1].dot(joint->axes[0]) * joint->axes[0]).normalized();
      break;
    }
    case JointType::kRevolute: {
      const Eigen::Vector3d point(fit.line[0], fit.line[1], fit.line[2]);
      const Eigen::Vector3d direction =
          Eigen::Vector3d(fit.line[3], fit.line[4], fit.line[5]).normalized();
      // Report the point of the axis nearest the segments' midpoint: where along a hinge axis
      // the centre lies is never determined by the motion.
      const Eigen::Vector3d midpoint = 0.5 * (motion.parent_origin + motion.child_origin) - fit.o;
      joint->center = point + direction * direction.dot(midpoint - point) + fit.o;
      joint->axes[0] = direction;
      break;
    }
    case JointType::kRigid:
      break;
  }
}

// K in the world frame, from the fitted offset and the fitted axes it is measured from.
DualQuaterniond ChildOffset(const JointFit& fit, const Joint& joint) {
  Eigen::Vector3d g1 = Eigen::Vector3d::Zero(), g2 = Eigen::Vector3d::Zero();
  if (fit.type == JointType::kUniversal) {
    g1 = joint.axes[0];
    g2 = joint.axes[1];
  } else if (fit.type == JointType::kRevolute) {
    g1 = g2 = joint.axes[0];
  }
  const DualQuaterniond offset_local =
      Offset(OffsetRotation(fit.type, fit.offset, g1, g2, fit.across), fit.offset);
  return fit.from_local * offset_local * fit.to_local;
}

// The reference sample's angles, which the fit left out (AddSamples), now that K is known.
void SolveReferenceAngles(const JointFit& fit, const JointMotion& motion, JointSolution* out) {
  const int dof = fit.dof;
  for (std::size_t i = 0; i < motion.relative.size(); ++i) {
    if (motion.frames[i] != motion.reference_frame) continue;
    JointIkOptions ik;
    ik.dual_weight = fit.dual_weight;
    ik.offset = out->child_offset;
    SolveJointAngles(out->joint, motion.relative[i], i ? &out->angles[(i - 1) * dof] : nullptr,
                     &out->angles[i * dof], ik, fit.o);
  }
}

JointUncertainty Uncertainty(const JointFit& fit, const JointMotion& motion,
                             const JointSolution& out) {
  const internal::StructureBlocks structure =
      internal::StructureAtSolution(fit.type, fit.rotation, fit.line, fit.options.child_offset);
  std::array<Eigen::Vector3d, 2> axes_world = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (std::size_t k = 0; k < 2 && k < out.joint.axes.size(); ++k)
    axes_world[k] = out.joint.axes[k];
  // Both solvers' residual at the solution (the offset block holds the solution for both).
  const internal::PreparedJoint solution = fit.shared_structure->At(fit.structure_blocks.data());
  return internal::MeasureUncertainty(fit.type, structure, fit.samples, solution, fit.loss.get(),
                                      axes_world, motion.parent_origin - fit.o,
                                      motion.child_origin - fit.o, fit.dual_weight,
                                      fit.loss ? -1.0 : 2 * out.report.final_cost);
}

// The structure, K, every sample's angles and the uncertainty of a joint with hinges.
void SolveStructure(JointType type, const JointMotion& motion, const JointEstimate& initial,
                    const JointSynthesisOptions& options, JointSolution* out) {
  JointFit fit(type, motion, initial, options, out->angles.data());
  AddSamples(motion, initial.joint, &fit);
  AddProjectedCosts(&fit);
  fit.Constrain(fit.problem);
  CountStructureParameters(&fit);
  FitStructure(fit, &out->report);
  StoreStructure(fit, initial.joint, motion, &out->joint);
  out->child_offset = ChildOffset(fit, out->joint);
  if (options.child_offset) SolveReferenceAngles(fit, motion, out);
  out->uncertainty = Uncertainty(fit, motion, *out);
}

}  // namespace

void JointSynthesisOptions::Validate() const {
  if (!(translation_scale_m >= 0 && std::isfinite(translation_scale_m))) {
    throw InputError(
        "--translation-scale must be 0 (the paper's metric) or a length in metres, got " +
        std::to_string(translation_scale_m));
  }
  if (!(loss_scale > 0)) throw InputError("--loss-scale must be positive");
  if (max_iterations < 1) throw InputError("--max-iterations must be at least 1");
}

JointErrors MeasureJointErrors(const Joint& joint, const std::vector<double>& angles,
                               const std::vector<DualQuaterniond>& relative,
                               const Eigen::Vector3d& point, const DualQuaterniond& offset) {
  ErrorStatistics dq, position, rotation;
  const int dof = joint.Dof();
  for (std::size_t i = 0; i < relative.size(); ++i) {
    const DualQuaterniond model = joint.Displacement(dof ? &angles[i * dof] : nullptr) * offset;
    const DisplacementError e = CompareDisplacements(model, relative[i], point);
    dq.Add(e.dq);
    position.Add(e.position_m);
    rotation.Add(e.rotation_rad);
  }
  return {{dq.Rms(), dq.max()}, {position.Rms(), position.max()}, {rotation.Rms(), rotation.max()}};
}

std::vector<HingeRange> ObservedRanges(const Joint& joint, const std::vector<double>& angles) {
  const int dof = joint.Dof();
  const std::vector<std::string> hinges = joint.HingeNames();
  std::vector<HingeRange> ranges;
  for (int k = 0; k < dof; ++k) {
    HingeRange range{hinges[k], 0.0, 0.0};
    for (std::size_t i = k; i < angles.size(); i += dof) {
      range.min = std::min(range.min, angles[i]);
      range.max = std::max(range.max, angles[i]);
    }
    ranges.push_back(range);
  }
  return ranges;
}

JointSolution SolveJoint(const std::string& name, JointType type, const JointMotion& motion,
                         const JointEstimate& initial, const JointSynthesisOptions& options) {
  options.Validate();
  const auto start = Clock::now();
  JointSolution out;
  out.frames = motion.frames;
  out.joint = initial.joint;
  out.joint.name = name;
  out.joint.type = type;
  out.angles = initial.angles;
  out.gimbal_margin_rad = initial.gimbal_margin_rad;
  if (DegreesOfFreedom(type) > 0 && !motion.relative.empty()) {
    SolveStructure(type, motion, initial, options, &out);
  }
  out.errors = MeasureJointErrors(out.joint, out.angles, motion.relative, motion.child_origin,
                                  out.child_offset);
  out.ranges = ObservedRanges(out.joint, out.angles);
  out.report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace humsynth::synth
