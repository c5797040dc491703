#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/model/skeleton_kinematics.h>
#include <humsynth/synth/synthesis/joint_estimate.h>
#include <humsynth/synth/synthesis/joint_ik.h>
#include <humsynth/synth/synthesis/joint_observability.h>
#include <humsynth/synth/synthesis/marker_placement.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "base/internal/enum_words.h"
#include "base/internal/text_format.h"
#include "synthesis/internal/gimbal_margin.h"
#include "synthesis/internal/reference_pose.h"

namespace humsynth::synth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fills NaN runs of a series by linear interpolation between the nearest known values (held
// constant before the first and after the last); returns how many values were filled.
int Interpolate(std::vector<double>& series, std::size_t stride, std::size_t offset,
                std::size_t count) {
  int filled = 0;
  std::size_t last = count;  // index of the last known value, count = none yet
  for (std::size_t i = 0; i < count; ++i) {
    const double v = series[i * stride + offset];
    if (std::isnan(v)) continue;
    const std::size_t from = last == count ? 0 : last + 1;
    for (std::size_t j = from; j < i; ++j) {
      const double a = last == count ? v : series[last * stride + offset];
      const double t = last == count ? 1.0 : double(j - last) / double(i - last);
      series[j * stride + offset] = a + t * (v - a);
      ++filled;
    }
    last = i;
  }
  if (last != count) {
    for (std::size_t j = last + 1; j < count; ++j) {
      series[j * stride + offset] = series[last * stride + offset];
      ++filled;
    }
  }
  return filled;
}

// Indices of the samples the structure is fitted to.
std::vector<std::size_t> SelectSamples(const JointMotion& motion, const SynthesisOptions& options) {
  const std::size_t n = motion.relative.size();
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  const std::size_t k = static_cast<std::size_t>(options.max_frames);
  if (options.frame_selection == FrameSelection::kAll || k == 0 || k >= n) return all;
  std::vector<std::size_t> chosen;
  if (options.frame_selection == FrameSelection::kEven) {
    for (std::size_t j = 0; j < k; ++j) chosen.push_back(j * (n - 1) / (k - 1 > 0 ? k - 1 : 1));
    return chosen;
  }
  // kInformative: farthest-point sampling in rotation, from the reference sample outwards.
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  for (std::size_t j = 0; j < k; ++j) {
    chosen.push_back(next);
    const Eigen::Quaterniond q = motion.relative[next].real();
    std::size_t farthest = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = 1.0 - std::abs(q.coeffs().dot(motion.relative[i].real().coeffs()));
      distance[i] = std::min(distance[i], d);
      if (distance[i] > distance[farthest]) farthest = i;
    }
    next = farthest;
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

JointMotion Subset(const JointMotion& motion, const std::vector<std::size_t>& samples) {
  JointMotion out;
  out.parent_origin = motion.parent_origin;
  out.child_origin = motion.child_origin;
  out.reference_frame = motion.reference_frame;
  for (std::size_t i : samples) {
    out.frames.push_back(motion.frames[i]);
    out.relative.push_back(motion.relative[i]);
  }
  return out;
}

// The structure fitted on `samples` (averaged over `repeats` interleaved subsets), with the
// angles of every sample of `motion` by inverse kinematics unless the fit used them all.
JointSolution FitJoint(const std::string& name, JointType type, const JointMotion& motion,
                       const SynthesisOptions& options, std::vector<std::string>& notes) {
  const std::vector<std::size_t> samples = SelectSamples(motion, options);
  const int repeats =
      std::max(1, std::min<int>(options.repeats, static_cast<int>(samples.size()) / 3));
  if (samples.size() == motion.relative.size() && repeats == 1) {
    // The start's structure from 400 samples at most: SolveJoint's own subset fit refines it
    // from there (and past 400 samples fits 200–400 first), so more would only cost time.
    constexpr std::size_t kStartSamples = 400;
    return SolveJoint(name, type, motion, EstimateJoint(name, type, motion, kStartSamples),
                      options.joint);
  }
  std::vector<JointSolution> solutions;
  for (int r = 0; r < repeats; ++r) {
    std::vector<std::size_t> group;
    for (std::size_t j = r; j < samples.size(); j += repeats) group.push_back(samples[j]);
    const JointMotion part = Subset(motion, group);
    JointEstimate start = EstimateJoint(name, type, part);
    // Every repeat keeps the first one's S triad so their angles and centres are comparable.
    if (r > 0 && type == JointType::kSpherical) start.joint.axes = solutions[0].joint.axes;
    solutions.push_back(SolveJoint(name, type, part, start, options.joint));
  }
  JointSolution out = solutions[0];
  if (repeats > 1) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> axes(out.joint.axes.size(), Eigen::Vector3d::Zero());
    for (const JointSolution& s : solutions) {
      centre += s.joint.center;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const double sign = s.joint.axes[a].dot(solutions[0].joint.axes[a]) < 0 ? -1.0 : 1.0;
        axes[a] += sign * s.joint.axes[a];
      }
    }
    out.joint.center = centre / repeats;
    double spread = 0.0;
    for (const JointSolution& s : solutions)
      spread += (s.joint.center - out.joint.center).squaredNorm();
    if (type != JointType::kSpherical) {
      for (std::size_t a = 0; a < axes.size(); ++a) out.joint.axes[a] = axes[a].normalized();
      if (axes.size() == 2) {
        out.joint.axes[1] =
            (out.joint.axes[1] - out.joint.axes[1].dot(out.joint.axes[0]) * out.joint.axes[0])
                .normalized();
      }
    }
    char line[160];
    std::snprintf(line, sizeof line,
                  "%s: %d repeated syntheses averaged; their centres spread "
                  "%.2f mm rms",
                  name.c_str(), repeats, 1e3 * std::sqrt(spread / repeats));
    notes.push_back(line);
  }
  // Angles of every frame on the final structure (inverse kinematics, continuous).
  const int dof = out.joint.Dof();
  JointIkOptions ik;
  ik.dual_weight =
      options.joint.translation_scale_m > 0 ? 1.0 / options.joint.translation_scale_m : 1.0;
  const Eigen::Vector3d o =
      options.joint.local_origin
          ? Eigen::Vector3d(0.5 * (motion.parent_origin + motion.child_origin))
          : Eigen::Vector3d::Zero();
  out.frames = motion.frames;
  out.angles.assign(motion.relative.size() * dof, 0.0);
  ik.offset = out.child_offset;
  for (std::size_t i = 0; dof > 0 && i < motion.relative.size(); ++i) {
    SolveJointAngles(out.joint, motion.relative[i], i ? &out.angles[(i - 1) * dof] : nullptr,
                     &out.angles[i * dof], ik, o);
  }
  out.errors = MeasureJointErrors(out.joint, out.angles, motion.relative, motion.child_origin,
                                  out.child_offset);
  out.ranges = ObservedRanges(out.joint, out.angles);
  double seconds = 0.0;
  for (const JointSolution& s : solutions) seconds += s.report.seconds;
  out.report.seconds = seconds;
  return out;
}

// The trajectory of every capture frame from each joint's angles over its frames: the root is
// the captured pelvis frame (NaN where untracked), gaps in a joint's frames interpolated.
Trajectory FillTrajectory(const SegmentFrames& frames, const Skeleton& skeleton,
                          const std::vector<JointSolution>& solutions,
                          std::vector<std::string>& messages) {
  Trajectory t;
  t.hinges = skeleton.HingeNames();
  const int n = frames.frame_count;
  const std::size_t h = t.hinges.size();
  t.time_s.resize(n);
  t.root.resize(n);
  t.angles.assign(static_cast<std::size_t>(n) * h, kNaN);
  const SegmentTrack* pelvis = frames.find("pelvis");
  const DualQuaterniond unknown(Eigen::Quaterniond(kNaN, kNaN, kNaN, kNaN),
                                Eigen::Quaterniond(kNaN, kNaN, kNaN, kNaN));
  for (int f = 0; f < n; ++f) {
    t.time_s[f] = frames.rate_hz > 0 ? f / frames.rate_hz : f;
    t.root[f] = pelvis->tracked[f] ? pelvis->pose[f] : unknown;
  }
  std::size_t column = 0;
  for (const JointSolution& s : solutions) {
    const int dof = s.joint.Dof();
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      for (int k = 0; k < dof; ++k) {
        t.angles[static_cast<std::size_t>(s.frames[i]) * h + column + k] = s.angles[i * dof + k];
      }
    }
    int filled = 0;
    for (int k = 0; k < dof; ++k) filled += Interpolate(t.angles, h, column + k, n);
    if (filled > 0) {
      messages.push_back(s.joint.name + ": " + std::to_string(filled / std::max(dof, 1)) +
                         " frames without both segments tracked: angles interpolated");
    }
    column += dof;
  }
  return t;
}

// Each segment's captured frame in the refined model: K_s = D_s(f)⁻¹·P_s(f) (P_s = D_s·K_s),
// averaged over the frames the refinement fitted, with D_s its refined poses. Synthesis' K_s
// came from its own structure: kept beside the refined one, the model's segment frames follow
// the captured ones less closely over every frame of the capture, not only those refined on (on
// generated walk, dance and rom, seeds 1–2, 1,200 frames, each joint's angles from its segment
// frames: 0.05–0.7 mm rms further at 1 mm noise, 0.5–1.2 mm with 5 mm/rad of soft-tissue
// artefact).
std::map<std::string, DualQuaterniond> RefitReferenceFrames(const SegmentFrames& frames,
                                                            const RefinementResult& refined) {
  const Skeleton& skeleton = refined.skeleton;
  const SkeletonKinematics kinematics(skeleton);
  KinematicState state;
  std::vector<Eigen::Vector4d> turns(skeleton.segments.size(), Eigen::Vector4d::Zero());
  std::vector<Eigen::Vector3d> shifts(skeleton.segments.size(), Eigen::Vector3d::Zero());
  std::vector<int> counts(skeleton.segments.size(), 0);
  const std::size_t hinges = refined.poses.hinges.size();
  for (std::size_t i = 0; i < refined.frames.size(); ++i) {
    const int f = refined.frames[i];
    kinematics.Pose(kinematics.RootDisplacement(refined.poses.root[i]),
                    &refined.poses.angles[i * hinges], state);
    for (std::size_t s = 0; s < skeleton.segments.size(); ++s) {
      const SegmentTrack* track = frames.find(skeleton.segments[s].name);
      if (!track->tracked[f]) continue;
      const DualQuaterniond k = state.segments[s].ToDualQuaternion().conjugate() * track->pose[f];
      // q and −q are one turn: add each on the side of the sum so far.
      const Eigen::Vector4d q = k.rotation().coeffs();
      turns[s] += (turns[s].dot(q) < 0 ? -1.0 : 1.0) * q;
      shifts[s] += k.translation();
      ++counts[s];
    }
  }
  std::map<std::string, DualQuaterniond> out;
  for (std::size_t s = 0; s < skeleton.segments.size(); ++s) {
    if (!counts[s]) continue;
    out[skeleton.segments[s].name] = DualQuaterniond::FromRotationTranslation(
        Eigen::Quaterniond(Eigen::Vector4d(turns[s].normalized())), shifts[s] / counts[s]);
  }
  return out;
}

// World ← segment frame at the reference configuration, K_s, for every segment of the skeleton:
// `refitted` where it has the segment, else offset_s·pose_s(ref), which is synthesis' frame site
// where the segment is tracked at the reference.
std::map<std::string, DualQuaterniond> ReferenceFrames(
    const SegmentFrames& frames, const Skeleton& skeleton,
    const std::map<std::string, DualQuaterniond>& offsets,
    const std::map<std::string, DualQuaterniond>& refitted) {
  std::map<std::string, DualQuaterniond> out;
  for (const SegmentDef& segment : skeleton.segments) {
    const auto refit = refitted.find(segment.name);
    out[segment.name] =
        refit != refitted.end()
            ? refit->second
            : offsets.at(segment.name) * frames.find(segment.name)->pose[frames.reference_frame];
  }
  return out;
}

// The joint's motion over `samples` in the world at the reference, what its Ĵ(θ) matches:
// P_s = D_s·K_s and D_child = D_parent·Ĵ(θ) give Ĵ(θ) = K_p·P_p(f)⁻¹·P_c(f)·K_c⁻¹.
std::vector<DualQuaterniond> WorldMotion(const SegmentFrames& frames, const SkeletonJoint& joint,
                                         const std::vector<int>& samples,
                                         const std::map<std::string, DualQuaterniond>& sites) {
  const SegmentTrack* parent = frames.find(joint.parent);
  const SegmentTrack* child = frames.find(joint.child);
  const DualQuaterniond k_parent = sites.at(joint.parent);
  const DualQuaterniond k_child_inverse = sites.at(joint.child).conjugate();
  std::vector<DualQuaterniond> out;
  out.reserve(samples.size());
  for (int f : samples) {
    out.push_back(k_parent * parent->pose[f].conjugate() * child->pose[f] * k_child_inverse);
  }
  return out;
}

// The joints the refinement moved far beyond what the per-joint synthesis found them uncertain
// by (JointUncertainty), each with its largest such move in words, the worst first. Both estimate one joint;
// where the model fits the markers they differ by a few σ (on the generated performer, with
// soft-tissue artefact too, at most 5σ for centres and 12σ for axes: 9 mm and 8°). Real
// captures the model does not fit (a trunk or shoulder girdle that bends where the model has
// one joint, markers on soft tissue, limbs a trial leaves unmoved) let the bundle buy a slightly
// better marker fit with moves of 16–220σ, centres 4–19 cm and axes 16–140°, which no joint
// makes. A move counts when it passes both 10σ and an
// absolute 20 mm (a centre, or an R axis line across its axis) or 15° (an axis).
struct ImplausibleMove {
  std::string joint;
  std::string move;  // "hip_l's centre would move 43.1 mm, 26× the 1.7 mm σ synthesis found"
  double sigmas = 0.0;
};

std::vector<ImplausibleMove> ImplausibleMoves(const Skeleton& synthesized,
                                              const Skeleton& refined) {
  constexpr double kSigmas = 10.0, kCentreM = 0.02, kAxisRad = 15.0 * M_PI / 180.0;
  std::vector<ImplausibleMove> out;
  char line[200];
  for (std::size_t j = 0; j < synthesized.joints.size(); ++j) {
    const SkeletonJoint& before = synthesized.joints[j];
    const SkeletonJoint& after = refined.joints[j];
    if (before.type == JointType::kRigid || !before.uncertainty) continue;
    const JointUncertainty& u = *before.uncertainty;
    const bool revolute = before.type == JointType::kRevolute;
    ImplausibleMove worst{before.name, {}, 0.0};
    const Eigen::Vector3d step = after.center - before.center;
    const double moved = revolute ? step.cross(after.axes[0]).norm() : step.norm();
    const double sigma = revolute ? u.line_m : u.centre_m;
    if (moved > kCentreM && moved > kSigmas * sigma) {
      worst.sigmas = moved / std::max(sigma, 1e-12);
      std::snprintf(line, sizeof line,
                    "%s's %s would move %.1f mm, %.0f× the %.1f mm σ synthesis found",
                    before.name.c_str(), revolute ? "axis line" : "centre", 1e3 * moved,
                    worst.sigmas, 1e3 * sigma);
      worst.move = line;
    }
    for (std::size_t k = 0; k < before.axes.size() && k < u.axes_rad.size(); ++k) {
      const double turned =
          std::atan2(after.axes[k].cross(before.axes[k]).norm(), after.axes[k].dot(before.axes[k]));
      if (turned > kAxisRad && turned > kSigmas * u.axes_rad[k] &&
          turned > worst.sigmas * u.axes_rad[k]) {
        worst.sigmas = turned / std::max(u.axes_rad[k], 1e-12);
        std::snprintf(line, sizeof line,
                      "%s's axis %zu would turn %.1f°, %.0f× the %.2f° σ synthesis found",
                      before.name.c_str(), k + 1, turned * 180 / M_PI, worst.sigmas,
                      u.axes_rad[k] * 180 / M_PI);
        worst.move = line;
      }
    }
    if (!worst.move.empty()) out.push_back(std::move(worst));
  }
  std::sort(out.begin(), out.end(), [](const ImplausibleMove& a, const ImplausibleMove& b) {
    return a.sigmas > b.sigmas;
  });
  return out;
}

// rms over the frames `fit` fitted of each frame's marker rms; NaN when it fitted none.
double OverallRms(const MarkerIkResult& fit) {
  double sum = 0.0;
  int n = 0;
  for (double r : fit.rms_m) {
    if (!std::isnan(r)) sum += r * r, ++n;
  }
  return n ? std::sqrt(sum / n) : kNaN;
}

// Refines the synthesized skeleton on the captured markers, refits the frame sites to it, finds
// every frame's angles on the refined structure from the segment frames, joint by joint as
// synthesis does, with each joint's errors and observed ranges measured again, and fits the
// markers on it. `fit` is the marker fit on synthesis' structure, where the refinement's poses
// start; it becomes the refined structure's when the refinement is taken. False when the
// refinement had nothing to fit, moved joints beyond belief round after round, or would not
// bring the whole capture's markers closer (its messages say which), and `out` and `fit` are as
// they came.
bool RefineOnMarkers(const SegmentFrames& frames, const SynthesisOptions& options,
                     const std::map<std::string, DualQuaterniond>& offsets, SynthesisResult& out,
                     MarkerIkResult& fit) {
  RefinementOptions refinement;
  refinement.frames = options.refine_frames;
  // Its poses start from the marker fit on synthesis' structure: segment-frame poses jump where
  // clusters are few or swap labels, and the bundle's robust loss would leave such a frame where
  // it starts (HDM05's walk: 94 mm marker rms over the refined frames from segment-frame poses).
  const Trajectory& poses = fit.trajectory;
  // A joint moved beyond belief is held as synthesis found it and the rest refined again: the
  // markers and the joint model disagree at that joint (a shoulder girdle that moves, a wrist
  // a trial leaves still), not necessarily elsewhere. Three rounds at most.
  constexpr int kRounds = 3;
  std::vector<std::string> holds;
  RefinementResult refined;
  for (int round = 1;; ++round) {
    refined = RefineSkeleton(out.skeleton, frames.markers, poses, refinement);
    if (refined.frames.empty()) {
      out.messages.insert(out.messages.end(), refined.messages.begin(), refined.messages.end());
      return false;
    }
    const std::vector<ImplausibleMove> beyond = ImplausibleMoves(out.skeleton, refined.skeleton);
    if (beyond.empty()) break;
    if (round == kRounds) {
      // The rms line, then why the structure stays synthesis': a joint's lines would only
      // confuse.
      out.messages.push_back(refined.messages.back());
      out.messages.push_back("refinement not taken: with " + std::to_string(holds.size()) +
                             " joint(s) held, " + beyond.front().move +
                             "; the markers and the joint model disagree there, so the "
                             "per-joint synthesis stands");
      return false;
    }
    for (const ImplausibleMove& m : beyond) {
      holds.push_back(m.joint + ": held as synthesis found it: refined with the rest, " + m.move +
                      ", which no joint does; the markers and the joint model disagree there");
      refinement.held_joints.push_back(m.joint);
    }
  }
  const std::map<std::string, DualQuaterniond> sites =
      ReferenceFrames(frames, refined.skeleton, offsets, RefitReferenceFrames(frames, refined));
  Skeleton skeleton = std::move(refined.skeleton);
  // The frame sites refitted, and the markers' places in their bodies with them (the root's body
  // origin is its frame site).
  std::vector<Eigen::Vector3d> references;
  for (const SkeletonMarker& m : skeleton.markers)
    references.push_back(skeleton.MarkerReference(m));
  for (auto& [segment, site] : skeleton.frame_sites) site = sites.at(segment);
  for (std::size_t m = 0; m < references.size(); ++m) {
    skeleton.markers[m].local = references[m] - skeleton.BodyOrigin(skeleton.markers[m].segment);
  }
  JointIkOptions ik;
  ik.dual_weight =
      options.joint.translation_scale_m > 0 ? 1.0 / options.joint.translation_scale_m : 1.0;
  std::vector<JointSolution> series = out.solutions;
  for (std::size_t j = 0; j < series.size(); ++j) {
    SkeletonJoint& joint = skeleton.joints[j];
    JointSolution& s = series[j];
    s.joint = joint.joint();
    const int dof = s.joint.Dof();
    if (dof == 0) continue;
    const std::vector<DualQuaterniond> motion = WorldMotion(frames, joint, s.frames, sites);
    const Eigen::Vector3d child_origin = sites.at(joint.child).translation();
    const Eigen::Vector3d o =
        options.joint.local_origin
            ? Eigen::Vector3d(0.5 * (sites.at(joint.parent).translation() + child_origin))
            : Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < motion.size(); ++i) {
      SolveJointAngles(s.joint, motion[i], i ? &s.angles[(i - 1) * dof] : nullptr,
                       &s.angles[i * dof], ik, o);
    }
    joint.error = MeasureJointErrors(s.joint, s.angles, motion, child_origin);
    joint.hinge_ranges = ObservedRanges(s.joint, s.angles);
  }
  std::vector<std::string> notes;
  Trajectory trajectory = FillTrajectory(frames, skeleton, series, notes);
  // Taken only when the whole capture's markers come closer: the bundle fits a few hundred
  // frames, and a structure that fits them better can fit the rest worse (c3dorg's gait trial:
  // 5.4 → 5.2 mm over the refined frames, 6.0 → 6.4 mm over all).
  MarkerIkResult refit = SolveMarkerIk(skeleton, frames.markers, trajectory, options.marker_fit);
  const double before = OverallRms(fit), after = OverallRms(refit);
  if (!(after < before)) {
    out.messages.push_back(refined.messages.back());
    char line[200];
    std::snprintf(line, sizeof line,
                  "refinement not taken: over the whole capture the markers would fit at %.2f mm "
                  "rms, not closer than the %.2f mm of synthesis' structure",
                  1e3 * after, 1e3 * before);
    out.messages.push_back(line);
    return false;
  }
  out.messages.insert(out.messages.end(), holds.begin(), holds.end());
  out.messages.insert(out.messages.end(), refined.messages.begin(), refined.messages.end());
  out.messages.insert(out.messages.end(), notes.begin(), notes.end());
  out.skeleton = std::move(skeleton);
  out.trajectory = std::move(trajectory);
  fit = std::move(refit);
  return true;
}

// An S joint's triad is a gauge: any orthonormal triad reaches the same rotations. Synthesis
// chose it to keep the segment frames' rotations away from gimbal lock; where those frames jump
// (swapped labels, nearly collinear upper-arm markers) the marker fit's rotations can pass
// through it, and the first and third hinges then spin though the segment barely turns
// (hdm05_mm_walk_floor's shoulders, at 340 rad/s). Chosen again from the fit's rotations when
// that keeps them farther from it, the angles decomposed anew: the motion is the same. The
// joint's gimbal statement is then said of the trajectory's angles.
void RechooseSphericalTriads(SynthesisResult& out) {
  Trajectory& t = out.trajectory;
  const std::size_t h = t.hinges.size();
  const int n = t.FrameCount();
  std::size_t column = 0;
  for (std::size_t j = 0; j < out.skeleton.joints.size(); ++j) {
    SkeletonJoint& joint = out.skeleton.joints[j];
    const int dof = DegreesOfFreedom(joint.type);
    const std::size_t first = column;
    column += dof;
    if (joint.type != JointType::kSpherical) continue;
    std::vector<double> angles(static_cast<std::size_t>(n) * 3);
    for (int f = 0; f < n; ++f) {
      for (int k = 0; k < 3; ++k) angles[f * 3 + k] = t.angles[f * h + first + k];
    }
    const Joint before = joint.joint();
    std::vector<DualQuaterniond> rotations;
    for (int f = 0; f < n; ++f) {
      if (!std::isnan(angles[f * 3])) rotations.push_back(before.Displacement(&angles[f * 3]));
    }
    if (rotations.empty()) continue;
    const double margin = internal::GimbalMargin(angles);
    double chosen_margin = 0.0;
    Joint after = before;
    after.axes = ChooseSphericalTriad(rotations, &chosen_margin);
    // Worth a new triad only when it gains clearly: 10°, the observability statements' own
    // margin of gimbal lock.
    const bool rechoose = chosen_margin > margin + 10.0 * M_PI / 180;
    if (rechoose) {
      std::size_t r = 0;
      const double* previous = nullptr;
      for (int f = 0; f < n; ++f) {
        double* a = &angles[f * 3];
        if (std::isnan(a[0])) continue;
        EstimateAngles(after, rotations[r++].real(), a);
        for (int k = 0; previous && k < 3; ++k) {
          a[k] += 2 * M_PI * std::round((previous[k] - a[k]) / (2 * M_PI));
        }
        previous = a;
      }
      for (int f = 0; f < n; ++f) {
        for (int k = 0; k < 3; ++k) t.angles[f * h + first + k] = angles[f * 3 + k];
      }
      joint.axes = after.axes;
    }
    // The statement tells of the angles the trajectory holds, not of the segment frames'.
    const double final_margin = internal::GimbalMargin(angles);
    const std::string old_statement = GimbalStatement(out.solutions[j].gimbal_margin_rad);
    joint.observability.erase(
        std::remove(joint.observability.begin(), joint.observability.end(), old_statement),
        joint.observability.end());
    if (std::string statement = GimbalStatement(final_margin); !statement.empty()) {
      joint.observability.push_back(std::move(statement));
    }
    if (!rechoose) continue;
    char line[200];
    std::snprintf(line, sizeof line,
                  "%s: S axes chosen again from the marker fit's rotations, which came within "
                  "%.1f° of gimbal lock with synthesis' axes and stay %.1f° away now",
                  joint.name.c_str(), margin * 180 / M_PI, final_margin * 180 / M_PI);
    out.messages.push_back(line);
  }
}

// The trajectory from the whole-body marker fit `fit` (started from the segment-frame one), and
// the hinge ranges the avatar limits its joints to from it.
void FitAnglesToMarkers(MarkerIkResult fit, SynthesisResult& out) {
  out.trajectory = std::move(fit.trajectory);
  fit.trajectory = {};
  RechooseSphericalTriads(out);
  const std::size_t h = out.trajectory.hinges.size();
  std::size_t column = 0;
  for (SkeletonJoint& joint : out.skeleton.joints) {
    const int dof = DegreesOfFreedom(joint.type);
    std::vector<double> angles;
    angles.reserve(out.trajectory.time_s.size() * dof);
    for (int f = 0; f < out.trajectory.FrameCount(); ++f) {
      for (int k = 0; k < dof; ++k) angles.push_back(out.trajectory.angles[f * h + column + k]);
    }
    joint.hinge_ranges = ObservedRanges(joint.joint(), angles);
    column += dof;
  }
  std::vector<double> rms;
  int worst = -1;
  for (std::size_t f = 0; f < fit.rms_m.size(); ++f) {
    if (std::isnan(fit.rms_m[f])) continue;
    rms.push_back(fit.rms_m[f]);
    if (worst < 0 || fit.rms_m[f] > fit.rms_m[worst]) worst = static_cast<int>(f);
  }
  if (!rms.empty()) {
    std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
    char line[200];
    std::snprintf(line, sizeof line,
                  "marker fit: %zu markers, per-frame rms median %.1f mm, worst %.1f mm at frame "
                  "%d; %d Gauss-Newton steps",
                  out.skeleton.markers.size(), 1e3 * rms[rms.size() / 2],
                  1e3 * fit.rms_m[worst], worst, fit.iterations);
    out.messages.push_back(line);
  }
  for (std::string& message : fit.messages) out.messages.push_back(std::move(message));
  fit.messages.clear();
  out.marker_fit = std::move(fit);
}

constexpr internal::EnumWords<AngleSource, 2> kAngleSourceWords = {
    {{AngleSource::kMarkers, "markers"}, {AngleSource::kSegments, "segments"}}};

constexpr internal::EnumWords<FrameSelection, 3> kFrameSelectionWords = {
    {{FrameSelection::kAll, "all"},
     {FrameSelection::kEven, "even"},
     {FrameSelection::kInformative, "informative"}}};

}  // namespace

std::string_view FrameSelectionName(FrameSelection selection) {
  return internal::WordOf(selection, kFrameSelectionWords);
}

FrameSelection ParseFrameSelection(std::string_view name, std::string_view where) {
  return internal::ValueOf(name, where, kFrameSelectionWords);
}

std::string_view AngleSourceName(AngleSource source) {
  return internal::WordOf(source, kAngleSourceWords);
}

AngleSource ParseAngleSource(std::string_view name, std::string_view where) {
  return internal::ValueOf(name, where, kAngleSourceWords);
}

void SynthesisOptions::Validate() const {
  joint.Validate();
  if (max_frames < 0 ||
      (frame_selection != FrameSelection::kAll && max_frames > 0 && max_frames < 3)) {
    throw InputError("--max-frames must be 0 (all) or at least 3, got " +
                     std::to_string(max_frames));
  }
  if (repeats < 1) throw InputError("--repeats must be at least 1, got " + std::to_string(repeats));
  if (refine) {
    RefinementOptions refinement;
    refinement.frames = refine_frames;
    refinement.Validate();
  }
  marker_fit.Validate();
}

SynthesisResult SynthesizeSkeleton(const SegmentFrames& frames, const SynthesisOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Validate();
  SynthesisResult out;
  if (!frames.find("pelvis")) {
    throw InputError(frames.source +
                     ": the pelvis is not tracked, and humsynth's skeleton hangs "
                     "from it (the root); check the marker set's pelvis markers");
  }
  Skeleton& skeleton = out.skeleton;
  skeleton.source = frames.source;
  skeleton.reference_frame = frames.reference_frame;
  skeleton.reference_time_s = frames.rate_hz > 0 ? frames.reference_frame / frames.rate_hz : 0.0;
  skeleton.segments.push_back({"pelvis", ""});
  // Each segment's captured-frame offset K_s in the world (P_s = D_s·K_s, with D_s the body's
  // displacement): the pelvis' is the world's own definition; each child's follows from its
  // joint's fit, K_c = K_p·J(θ*)·K, and turns its children's structure into the world.
  std::map<std::string, DualQuaterniond> offsets{{"pelvis", DualQuaterniond::Identity()}};
  auto add_site = [&](const std::string& segment) {
    const SegmentTrack* track = frames.find(segment);
    if (track->tracked[frames.reference_frame]) {
      skeleton.frame_sites[segment] = offsets.at(segment) * track->pose[frames.reference_frame];
    }
  };
  add_site("pelvis");
  auto in_skeleton = [&](const std::string& segment) {
    for (const SegmentDef& s : skeleton.segments) {
      if (s.name == segment) return true;
    }
    return false;
  };

  // Parents come before children in DefaultJoints(), so each chain is solved from its base.
  for (const JointDef& def : DefaultJoints()) {
    if (!in_skeleton(def.parent)) {
      if (frames.find(def.child)) {
        out.messages.push_back(def.name + ": left out, its parent segment " + def.parent +
                               " is not in the skeleton");
      }
      continue;
    }
    if (!frames.find(def.child)) {
      out.messages.push_back(def.name + ": left out, " + def.child + " is not tracked");
      continue;
    }
    const JointType type = options.topology.TypeOf(def);
    const JointMotion motion = RelativeJointMotion(frames, def.parent, def.child);
    if (std::string why = TooFewSamplesMessage(def.name, def.parent, def.child, motion);
        !why.empty()) {
      out.messages.push_back(std::move(why));
      continue;
    }
    JointSolution solution = FitJoint(def.name, type, motion, options, out.messages);
    SkeletonJoint joint;
    joint.name = def.name;
    joint.type = type;
    joint.parent = def.parent;
    joint.child = def.child;
    joint.center = solution.joint.center;
    joint.axes = solution.joint.axes;
    joint.error = solution.errors;
    joint.frames_used = static_cast<int>(SelectSamples(motion, options).size());
    joint.solve_seconds = solution.report.seconds;
    joint.hinge_ranges = solution.ranges;
    if (type != JointType::kRigid) {
      joint.uncertainty = solution.uncertainty;
      if (!solution.report.converged) {
        joint.observability.push_back("the solver stopped before converging: " +
                                      solution.report.message);
      }
    }
    for (std::string& statement : ObservabilityStatements(solution)) {
      joint.observability.push_back(std::move(statement));
    }
    skeleton.joints.push_back(std::move(joint));
    skeleton.segments.push_back({def.child, def.parent});
    out.solutions.push_back(std::move(solution));
  }

  // The reference configuration from every segment's reference markers at once (the joints
  // as pivots), then each joint's structure from its parent's captured frame into the world.
  if (options.joint.child_offset) {
    std::vector<internal::ReferenceLink> links;
    for (const JointSolution& solution : out.solutions) {
      const SkeletonJoint& joint = skeleton.joints[links.size()];
      int parent = -1;
      for (std::size_t j = 0; j < links.size(); ++j) {
        if (skeleton.joints[j].child == joint.parent) parent = static_cast<int>(j);
      }
      links.push_back({parent, solution.joint, solution.child_offset, frames.find(joint.child)});
    }
    const std::vector<std::vector<double>> theta_star = internal::ReferenceAngles(links);
    for (std::size_t j = 0; j < out.solutions.size(); ++j) {
      JointSolution& solution = out.solutions[j];
      internal::MoveAngleZero(theta_star[j], solution.joint, solution.angles,
                              solution.child_offset);
      solution.ranges = ObservedRanges(solution.joint, solution.angles);
    }
  }
  for (std::size_t j = 0; j < out.solutions.size(); ++j) {
    JointSolution& solution = out.solutions[j];
    SkeletonJoint& joint = skeleton.joints[j];
    const DualQuaterniond parent_offset = offsets.at(joint.parent);
    offsets[joint.child] = parent_offset * solution.child_offset;
    solution.joint.center = parent_offset.transformPoint(solution.joint.center);
    for (Eigen::Vector3d& axis : solution.joint.axes) {
      axis = (parent_offset.rotation() * axis).normalized();
    }
    joint.center = solution.joint.center;
    joint.axes = solution.joint.axes;
    joint.hinge_ranges = solution.ranges;
    add_site(joint.child);
  }
  skeleton.markers = PlaceMarkers(skeleton, frames);

  // The refinement starts from this trajectory and, once it moved the structure, finds every
  // frame's angles again; the notes of gaps are then said of that trajectory instead.
  std::vector<std::string> notes;
  out.trajectory = FillTrajectory(frames, skeleton, out.solutions, notes);
  if (skeleton.markers.empty() || !(options.refine || options.angles == AngleSource::kMarkers)) {
    out.messages.insert(out.messages.end(), notes.begin(), notes.end());
  } else {
    MarkerIkResult fit =
        SolveMarkerIk(skeleton, frames.markers, out.trajectory, options.marker_fit);
    if (!(options.refine && RefineOnMarkers(frames, options, offsets, out, fit))) {
      out.messages.insert(out.messages.end(), notes.begin(), notes.end());
    }
    if (options.angles == AngleSource::kMarkers) FitAnglesToMarkers(std::move(fit), out);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace humsynth::synth
