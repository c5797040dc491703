#include <ceres/loss_function.h>
#include <ceres/normal_prior.h>
#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/model/skeleton_kinematics.h>
#include <humsynth/synth/synthesis/skeleton_refinement.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "synthesis/internal/marker_residual.h"

namespace humsynth::synth {
namespace {

using internal::JointBlockSize;
using internal::RefinementModel;
using internal::SegmentMarkersResidual;

// A skeleton marker the capture has: its segment, its place among the segment's markers and its
// column in the captured markers.
struct TrackedMarker {
  int skeleton_index = 0;
  int segment = 0;
  int slot = 0;
  int column = 0;
};

// Every unknown of the bundle, as Ceres' parameter blocks point into it.
struct Unknowns {
  std::vector<int> frames;                  // capture frames
  int pinned = -1;                          // the reference frame's index in `frames`, or −1
  int block = 0;                            // per frame: ω, t, then each limb's angles
  std::vector<int> limb_start;              // where each limb's angles start in a frame's block
  std::vector<double> poses;                // per frame: its block
  std::vector<Eigen::Matrix3d> root_start;  // per frame: R0
  std::vector<double> markers;              // per segment, its markers' p_ref
  std::vector<int> segment_offset;          // per segment: where its markers start in `markers`
  std::vector<int> segment_markers;         // per segment: how many
  std::vector<double> joints;               // per joint: its block (JointBlockSize)
  std::vector<int> joint_offset;            // per joint: where its block starts, −1 for rigid
  std::vector<bool> held;                   // per joint: its block stays as it starts

  double* Root(int k) { return &poses[std::size_t(k) * block]; }
  double* Limb(int k, int limb) { return Root(k) + 6 + limb_start[limb]; }
  double* Markers(int segment) { return &markers[segment_offset[segment]]; }
  double* Joint(int j) { return &joints[joint_offset[j]]; }
};

// The blocks of one segment's residual in one frame, in SegmentMarkersResidual's order.
void ResidualBlocks(const RefinementModel& model, int segment, int k, Unknowns& x,
                    std::vector<double*>& blocks) {
  blocks.assign({x.Root(k)});
  const int limb = model.LimbOf(segment);
  if (limb >= 0) blocks.push_back(x.Limb(k, limb));
  blocks.push_back(x.Markers(segment));
  for (int j : model.Chain(segment)) blocks.push_back(x.Joint(j));
}

// The markers of `segment` that `frame` sees, in residuals of at most
// SegmentMarkersResidual::kMostMarkers each.
std::vector<std::vector<SegmentMarkersResidual::Seen>> SeenIn(
    const WorldMarkers& markers, const std::vector<TrackedMarker>& tracked, int frame,
    int segment) {
  std::vector<std::vector<SegmentMarkersResidual::Seen>> out;
  for (const TrackedMarker& t : tracked) {
    if (t.segment != segment || !markers.Visible(frame, t.column)) continue;
    if (out.empty() || out.back().size() == SegmentMarkersResidual::kMostMarkers)
      out.emplace_back();
    out.back().push_back({t.slot, markers.position(frame, t.column)});
  }
  return out;
}

std::vector<TrackedMarker> TrackedMarkers(const Skeleton& start, const WorldMarkers& markers,
                                          const RefinementModel& model,
                                          std::vector<std::string>& messages) {
  std::vector<TrackedMarker> out;
  for (std::size_t i = 0; i < start.markers.size(); ++i) {
    const SkeletonMarker& marker = start.markers[i];
    const int column = markers.find(marker.label);
    const int segment = model.SegmentIndex(marker.segment);
    if (column < 0 || segment < 0) {
      messages.push_back("refinement: marker " + marker.label + " left as it was, " +
                         (column < 0 ? "the capture does not have it"
                                     : "its segment " + marker.segment + " is not in the model"));
      continue;
    }
    int slot = 0;
    for (const TrackedMarker& before : out) slot += before.segment == segment;
    out.push_back({static_cast<int>(i), segment, slot, column});
  }
  return out;
}

// The frames to fit and their start: the root displacement and the angles of `poses`; the
// reference frame, pinned, at the reference configuration itself.
void StartFrames(const SkeletonKinematics& kinematics, const WorldMarkers& markers,
                 const Trajectory& poses, int reference_frame,
                 const std::vector<TrackedMarker>& tracked, const RefinementOptions& options,
                 const RefinementModel& model, Unknowns& x) {
  const int n = markers.FrameCount();
  const int hinges = model.HingeCount();
  std::vector<int> visible(n, 0);
  std::vector<bool> usable(n, false);
  for (int f = 0; f < n; ++f) {
    for (const TrackedMarker& m : tracked) visible[f] += markers.Visible(f, m.column);
    bool known = !poses.root[f].vector8().hasNaN();
    for (int h = 0; h < hinges && known; ++h) known = std::isfinite(poses.Angle(f, h));
    usable[f] = known;
  }
  x.frames = internal::SelectRefinementFrames(visible, usable, poses.angles, hinges, options.frames,
                                              reference_frame);
  x.block = 6;
  for (int l = 0; l < model.LimbCount(); ++l) {
    x.limb_start.push_back(x.block - 6);
    x.block += static_cast<int>(model.LimbHinges(l).size());
  }
  x.poses.assign(x.frames.size() * x.block, 0.0);
  for (std::size_t k = 0; k < x.frames.size(); ++k) {
    const int f = x.frames[k];
    const bool pinned = f == reference_frame;
    if (pinned) x.pinned = static_cast<int>(k);
    const RigidMotion root = kinematics.RootDisplacement(poses.root[f]);
    x.root_start.push_back(root.rotation);
    double* pose = x.Root(static_cast<int>(k));
    for (int c = 0; c < 3; ++c) pose[3 + c] = root.translation[c];
    for (int l = 0; l < model.LimbCount(); ++l) {
      const std::vector<int>& columns = model.LimbHinges(l);
      double* angles = x.Limb(static_cast<int>(k), l);
      for (std::size_t i = 0; i < columns.size(); ++i) {
        angles[i] = pinned ? 0.0 : poses.Angle(f, columns[i]);
      }
    }
  }
}

// Whether the start's observed hinge ranges leave a joint's structure undetermined.
bool Undetermined(const SkeletonJoint& joint, const RefinementOptions& options) {
  if (joint.hinge_ranges.empty()) return false;
  double widest = 0.0;
  for (const HingeRange& r : joint.hinge_ranges) widest = std::max(widest, r.max - r.min);
  return widest < options.least_range_rad;
}

void StartStructure(const Skeleton& start, const RefinementModel& model,
                    const std::vector<TrackedMarker>& tracked, const RefinementOptions& options,
                    Unknowns& x) {
  x.segment_markers.assign(model.SegmentCount(), 0);
  for (const TrackedMarker& m : tracked) ++x.segment_markers[m.segment];
  for (int s = 0; s < model.SegmentCount(); ++s) {
    x.segment_offset.push_back(static_cast<int>(x.markers.size()));
    x.markers.resize(x.markers.size() + 3 * x.segment_markers[s]);
  }
  for (const TrackedMarker& m : tracked) {
    const Eigen::Vector3d p = start.MarkerReference(start.markers[m.skeleton_index]);
    std::copy(p.data(), p.data() + 3, x.Markers(m.segment) + 3 * m.slot);
  }
  for (int j = 0; j < model.JointCount(); ++j) {
    const RefinementModel::Link& link = model.link(j);
    const int size = JointBlockSize(link.type);
    x.joint_offset.push_back(size ? static_cast<int>(x.joints.size()) : -1);
    const std::vector<std::string>& named = options.held_joints;
    x.held.push_back(size > 0 && (Undetermined(start.joints[j], options) ||
                                  std::find(named.begin(), named.end(), start.joints[j].name) !=
                                      named.end()));
    if (!size) continue;
    x.joints.insert(x.joints.end(), link.centre.data(), link.centre.data() + 3);
    if (size == 6) x.joints.insert(x.joints.end(), {0.0, 0.0, 0.0});
  }
}

// Adds one residual per marker each frame used sees, and the priors; returns the ordering that
// eliminates the limbs' angles first. The reference frame stays at the reference
// configuration: that fixes every gauge of the structure (the whole body's rigid motion, each
// segment's turn about its joint against the angles) to the body as the reference frame shows
// it, which is what "the world at the reference configuration" means.
std::shared_ptr<ceres::ParameterBlockOrdering> BuildProblem(
    const RefinementModel& model, const WorldMarkers& markers,
    const std::vector<TrackedMarker>& tracked, const RefinementOptions& options,
    ceres::LossFunction* loss, Unknowns& x, ceres::Problem& problem) {
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  const double w = options.prior_m_per_unit;
  std::vector<double*> blocks;
  for (std::size_t k = 0; k < x.frames.size(); ++k) {
    const int ki = static_cast<int>(k);
    problem.AddParameterBlock(x.Root(ki), 6);
    ordering->AddElementToGroup(x.Root(ki), 1);
    for (int l = 0; l < model.LimbCount(); ++l) {
      const int size = static_cast<int>(model.LimbHinges(l).size());
      problem.AddParameterBlock(x.Limb(ki, l), size);
      ordering->AddElementToGroup(x.Limb(ki, l), 0);
      if (ki == x.pinned) continue;
      // A hinge no visible marker of the frame sees is held at its start angle, as weakly as
      // the structure.
      problem.AddResidualBlock(
          new ceres::NormalPrior(w * ceres::Matrix::Identity(size, size),
                                 Eigen::Map<ceres::Vector>(x.Limb(ki, l), size)),
          nullptr, x.Limb(ki, l));
    }
    for (int segment = 0; segment < model.SegmentCount(); ++segment) {
      for (std::vector<SegmentMarkersResidual::Seen>& seen :
           SeenIn(markers, tracked, x.frames[k], segment)) {
        ResidualBlocks(model, segment, ki, x, blocks);
        // One residual per marker, so that each has its own loss: a marker that swaps labels
        // or slides pulls far less than one where it should be, and its segment's others not
        // at all.
        for (const SegmentMarkersResidual::Seen& marker : seen) {
          problem.AddResidualBlock(
              new SegmentMarkersResidual(model, segment, x.segment_markers[segment],
                                         x.root_start[k], {marker}),
              loss, blocks);
        }
      }
    }
    if (ki == x.pinned) {
      problem.SetParameterBlockConstant(x.Root(ki));
      for (int l = 0; l < model.LimbCount(); ++l) problem.SetParameterBlockConstant(x.Limb(ki, l));
    }
  }
  auto prior = [&](double* values, int size) {
    problem.AddResidualBlock(new ceres::NormalPrior(w * ceres::Matrix::Identity(size, size),
                                                    Eigen::Map<ceres::Vector>(values, size)),
                             nullptr, values);
    ordering->AddElementToGroup(values, 1);
  };
  for (int s = 0; s < model.SegmentCount(); ++s) {
    if (x.segment_markers[s]) prior(x.Markers(s), 3 * x.segment_markers[s]);
  }
  for (int j = 0; j < model.JointCount(); ++j) {
    const int size = JointBlockSize(model.link(j).type);
    if (size) prior(x.Joint(j), size);
  }
  return ordering;
}

// rms distance of the model's markers from the captured ones over every residual of the frames.
double MarkerRms(const RefinementModel& model, const WorldMarkers& markers,
                 const std::vector<TrackedMarker>& tracked, Unknowns& x) {
  double sum = 0.0;
  int count = 0;
  std::vector<double*> blocks;
  std::vector<double> r;
  for (std::size_t k = 0; k < x.frames.size(); ++k) {
    for (int segment = 0; segment < model.SegmentCount(); ++segment) {
      for (std::vector<SegmentMarkersResidual::Seen>& seen :
           SeenIn(markers, tracked, x.frames[k], segment)) {
        ResidualBlocks(model, segment, static_cast<int>(k), x, blocks);
        const SegmentMarkersResidual plain(model, segment, x.segment_markers[segment],
                                           x.root_start[k], std::move(seen));
        r.resize(plain.num_residuals());
        plain.Evaluate(blocks.data(), r.data(), nullptr);
        for (double v : r) sum += v * v;
        count += plain.num_residuals() / 3;
      }
    }
  }
  return count ? std::sqrt(sum / count) : 0.0;
}

// The start skeleton with the solved structure and markers, and what moved.
void Finish(const Skeleton& start, const SkeletonKinematics& kinematics,
            const RefinementModel& model, const std::vector<TrackedMarker>& tracked,
            const Trajectory& poses, Unknowns& x, RefinementResult& out) {
  Skeleton& skeleton = out.skeleton;
  for (int j = 0; j < model.JointCount(); ++j) {
    if (x.joint_offset[j] < 0) continue;
    const double* block = x.Joint(j);
    SkeletonJoint& joint = skeleton.joints[j];
    const SkeletonJoint& before = start.joints[j];
    const Eigen::Vector3d phi = joint.type == JointType::kSpherical
                                    ? Eigen::Vector3d::Zero()
                                    : Eigen::Vector3d(block[3], block[4], block[5]);
    const Eigen::Matrix3d turn = internal::RotationExp(phi);
    joint.center = Eigen::Map<const Eigen::Vector3d>(block);
    for (Eigen::Vector3d& axis : joint.axes) axis = (turn * axis).normalized();
    JointRefinement moved;
    moved.joint = joint.name;
    moved.type = joint.type;
    moved.held = x.held[j];
    moved.centre_moved_m = joint.type == JointType::kRevolute
                               ? (before.center - joint.center).cross(joint.axes[0]).norm()
                               : (before.center - joint.center).norm();
    if (joint.type != JointType::kSpherical) {
      for (std::size_t k = 0; k < joint.axes.size(); ++k) {
        moved.axes_turned_rad.push_back(std::atan2(joint.axes[k].cross(before.axes[k]).norm(),
                                                   joint.axes[k].dot(before.axes[k])));
      }
    }
    out.joints.push_back(std::move(moved));
  }
  for (std::size_t m = 0; m < tracked.size(); ++m) {
    SkeletonMarker& marker = skeleton.markers[tracked[m].skeleton_index];
    marker.local =
        Eigen::Map<const Eigen::Vector3d>(x.Markers(tracked[m].segment) + 3 * tracked[m].slot) -
        skeleton.BodyOrigin(marker.segment);
  }
  Trajectory& t = out.poses;
  t.hinges = poses.hinges;
  const std::size_t hinges = poses.hinges.size();
  t.angles.assign(x.frames.size() * hinges, 0.0);
  for (std::size_t k = 0; k < x.frames.size(); ++k) {
    const double* pose = x.Root(static_cast<int>(k));
    RigidMotion root;
    root.rotation =
        internal::RotationExp(Eigen::Vector3d(pose[0], pose[1], pose[2])) * x.root_start[k];
    root.translation = Eigen::Vector3d(pose[3], pose[4], pose[5]);
    t.time_s.push_back(poses.time_s[x.frames[k]]);
    t.root.push_back(kinematics.RootPose(root));
    for (int l = 0; l < model.LimbCount(); ++l) {
      const std::vector<int>& columns = model.LimbHinges(l);
      const double* angles = x.Limb(static_cast<int>(k), l);
      for (std::size_t i = 0; i < columns.size(); ++i)
        t.angles[k * hinges + columns[i]] = angles[i];
    }
  }
  out.frames = x.frames;
}

// Levenberg–Marquardt in two stages: first the frames' poses alone on the start's structure
// (cheap, the reduced system is then the roots' own 6 × 6 blocks), which is also the best the
// start's structure does on these frames (rms_before_m); then everything at once.
// - The start is synthesis', close enough that the problem is nearly linear there, so every
//   step is Gauss–Newton's (a trust region of 1e8 leaves LM's damping out until a step fails).
// - A step that lowers the cost by Δc is (δ/σ)² = Δc·ν/c long in units of the unknowns' own σ
//   (residual variance 2c/ν, ν the residuals less the unknowns): each stage stops once a step is
//   under 0.1σ, as the per-joint synthesis does, or after max_iterations.
void SolveBundle(const RefinementModel& model, const WorldMarkers& markers,
                 const std::vector<TrackedMarker>& tracked, const RefinementOptions& options,
                 Unknowns& x, RefinementResult& out) {
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::CauchyLoss loss(options.robust_scale_m);
  const std::shared_ptr<ceres::ParameterBlockOrdering> ordering =
      BuildProblem(model, markers, tracked, options, &loss, x, problem);
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_SCHUR;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.initial_trust_region_radius = 1e8;
  solver.max_num_iterations = options.max_iterations;
  const double redundancy = problem.NumResiduals() - problem.NumParameters();
  solver.function_tolerance = redundancy > 0 ? 0.01 / redundancy : 1e-6;
  solver.num_threads = 1;
  solver.logging_type =
      std::getenv("HUMSYNTH_LM_TRACE") ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  solver.minimizer_progress_to_stdout = solver.logging_type != ceres::SILENT;

  auto hold_structure = [&](bool hold) {
    auto set = [&](double* block) {
      hold ? problem.SetParameterBlockConstant(block) : problem.SetParameterBlockVariable(block);
    };
    for (int s = 0; s < model.SegmentCount(); ++s) {
      if (x.segment_markers[s]) set(x.Markers(s));
    }
    for (int j = 0; j < model.JointCount(); ++j) {
      if (x.joint_offset[j] >= 0 && !(x.held[j] && !hold)) set(x.Joint(j));
    }
  };
  ceres::Solver::Summary summary;
  hold_structure(true);
  // Ceres trims the ordering to the blocks a solve varies: each solve gets its own copy.
  solver.linear_solver_ordering = std::make_shared<ceres::ParameterBlockOrdering>(*ordering);
  ceres::Solve(solver, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.rms_before_m = MarkerRms(model, markers, tracked, x);
  hold_structure(false);
  solver.linear_solver_ordering = ordering;
  ceres::Solve(solver, &problem, &summary);
  out.iterations += static_cast<int>(summary.iterations.size()) - 1;
}

// `asked`: the joints the caller held (RefinementOptions::held_joints), which it speaks of itself.
void Describe(RefinementResult& out, const std::vector<std::string>& asked) {
  constexpr double kDegree = M_PI / 180.0;
  for (const JointRefinement& j : out.joints) {
    if (j.held) {
      if (std::find(asked.begin(), asked.end(), j.joint) == asked.end()) {
        out.messages.push_back(j.joint +
                               ": held as synthesis found it: its hinges barely moved, which "
                               "determines neither its centre nor its axes");
      }
      continue;
    }
    char line[200];
    int n = std::snprintf(line, sizeof line, "%s: refined on the markers: %s moved %.2f mm",
                          j.joint.c_str(), j.type == JointType::kRevolute ? "axis line" : "centre",
                          1e3 * j.centre_moved_m);
    for (std::size_t k = 0; k < j.axes_turned_rad.size() && n > 0 && n < int(sizeof line); ++k) {
      n += std::snprintf(line + n, sizeof line - n, "%s%.2f°", k ? ", " : ", axes turned ",
                         j.axes_turned_rad[k] / kDegree);
    }
    out.messages.push_back(line);
  }
  char line[200];
  std::snprintf(line, sizeof line,
                "refinement on %zu frames: marker rms %.2f mm with synthesis' structure, %.2f mm "
                "refined (%d iterations, %.2f s)",
                out.frames.size(), 1e3 * out.rms_before_m, 1e3 * out.rms_after_m, out.iterations,
                out.seconds);
  out.messages.push_back(line);
}

}  // namespace

void RefinementOptions::Validate() const {
  if (frames < 10) {
    throw InputError("refinement frames must be at least 10, got " + std::to_string(frames));
  }
  if (!(robust_scale_m > 0)) {
    throw InputError("the refinement's robust scale must be positive, got " +
                     std::to_string(robust_scale_m));
  }
  if (!(prior_m_per_unit > 0)) {
    throw InputError("the refinement's prior weight must be positive, got " +
                     std::to_string(prior_m_per_unit));
  }
  if (!(least_range_rad >= 0)) {
    throw InputError("the refinement's least hinge range must not be negative, got " +
                     std::to_string(least_range_rad));
  }
  if (max_iterations < 1) {
    throw InputError("the refinement's iterations must be at least 1, got " +
                     std::to_string(max_iterations));
  }
}

RefinementResult RefineSkeleton(const Skeleton& start, const WorldMarkers& markers,
                                const Trajectory& poses, const RefinementOptions& options) {
  const auto clock = std::chrono::steady_clock::now();
  options.Validate();
  RefinementResult out;
  out.skeleton = start;
  if (start.markers.empty() || markers.MarkerCount() == 0) {
    out.messages.push_back("refinement: left out, the skeleton has no captured markers on it");
    return out;
  }
  if (poses.hinges != start.HingeNames() || poses.FrameCount() != markers.FrameCount()) {
    throw std::invalid_argument(
        "RefineSkeleton: the poses are not of this skeleton's hinges and the markers' frames");
  }
  const RefinementModel model(start);
  const SkeletonKinematics kinematics(start);
  const std::vector<TrackedMarker> tracked = TrackedMarkers(start, markers, model, out.messages);
  Unknowns x;
  if (!tracked.empty()) {
    StartFrames(kinematics, markers, poses, start.reference_frame, tracked, options, model, x);
  }
  if (x.frames.empty()) {
    out.messages.push_back(
        "refinement: left out, no marker of the skeleton is in any frame "
        "with a known pose");
    return out;
  }
  StartStructure(start, model, tracked, options, x);
  if (x.pinned < 0) {
    out.messages.push_back(
        "refinement: the reference frame's pose is not known, so the refined structure's place "
        "in the world rests on its pull towards synthesis' alone");
  }
  SolveBundle(model, markers, tracked, options, x, out);
  out.rms_after_m = MarkerRms(model, markers, tracked, x);
  Finish(start, kinematics, model, tracked, poses, x, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock).count();
  Describe(out, options.held_joints);
  return out;
}

}  // namespace humsynth::synth
