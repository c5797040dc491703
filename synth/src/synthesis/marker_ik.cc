#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/model/skeleton_kinematics.h>
#include <humsynth/synth/synthesis/marker_ik.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace humsynth::synth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Fewer visible markers than this cannot fix the root's six degrees of freedom.
constexpr int kMinMarkers = 3;
// A marker of the model with the capture's column it is compared with.
struct ModelMarker {
  int segment = 0;
  int column = 0;  // in WorldMarkers
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  int skeleton_index = 0;  // in Skeleton::markers
};

// The unknowns of one frame are the root's 6 and the hinges: 33 for the default topology, and
// no more than 3 per joint of 15 segments in any. Fixed-capacity matrices keep the per-frame
// solve off the heap.
constexpr int kMaxUnknowns = 6 + 3 * 14;
using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxUnknowns, 1>;
using Square = Eigen::Matrix<double, kMaxUnknowns, kMaxUnknowns>;

// Solves A·x = b in place (b becomes x) for the symmetric positive definite A in the upper
// triangle of a's leading n×n block, which becomes U of A = UᵀU; false when A is not positive
// definite. Column by column, so every inner product runs down contiguous memory: for systems
// of this size, several times less work than a general blocked factorisation.
bool CholeskySolve(int n, Square& a, Vector& b) {
  // The reciprocals of U's diagonal: a division in the inner loop would stall it for its whole
  // latency, n²/2 times.
  std::array<double, kMaxUnknowns> inverse;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) {
      a(i, j) = (a(i, j) - a.col(i).head(i).dot(a.col(j).head(i))) * inverse[i];
    }
    const double d = a(j, j) - a.col(j).head(j).squaredNorm();
    if (!(d > 0)) return false;
    a(j, j) = std::sqrt(d);
    inverse[j] = 1.0 / a(j, j);
  }
  for (int i = 0; i < n; ++i) b[i] = (b[i] - a.col(i).head(i).dot(b.head(i))) * inverse[i];
  for (int i = n - 1; i >= 0; --i) {
    b[i] *= inverse[i];
    b.head(i) -= b[i] * a.col(i).head(i);
  }
  return true;
}

// One frame's unknowns: the root body's displacement and the hinge angles.
struct Pose {
  RigidMotion root;
  std::vector<double> angles;
};

class FrameFit {
 public:
  FrameFit(const Skeleton& skeleton, const WorldMarkers& markers, const MarkerIkOptions& options)
      : kinematics_(skeleton), markers_(markers), options_(options) {
    for (const SkeletonMarker& m : skeleton.markers) {
      const int column = markers.find(m.label);
      const int segment = kinematics_.SegmentIndex(m.segment);
      if (column < 0 || segment < 0) continue;
      model_.push_back({segment, column, skeleton.MarkerReference(m),
                        static_cast<int>(&m - skeleton.markers.data())});
    }
    const int h = kinematics_.HingeCount();
    lower_.assign(h, -std::numeric_limits<double>::infinity());
    upper_.assign(h, std::numeric_limits<double>::infinity());
    const std::vector<std::string> hinges = skeleton.HingeNames();
    for (const SkeletonJoint& joint : skeleton.joints) {
      for (const HingeRange& range : joint.hinge_ranges) {
        const auto at = std::find(hinges.begin(), hinges.end(), range.hinge);
        if (at == hinges.end()) continue;
        // A range a turn wide or more (angles that wrapped in the segment-frame solution) limits
        // nothing a hinge can reach.
        if (range.max - range.min + 2 * options.range_margin_rad >= 2 * M_PI) continue;
        lower_[at - hinges.begin()] = range.min - options.range_margin_rad;
        upper_[at - hinges.begin()] = range.max + options.range_margin_rad;
      }
    }
    const int n = 6 + h;
    gradient_.resize(n);
  }

  const SkeletonKinematics& kinematics() const { return kinematics_; }
  // Skeleton::markers index of the k-th fitted marker.
  int SkeletonIndex(std::size_t k) const { return model_[k].skeleton_index; }

  int VisibleCount(int frame) const {
    int n = 0;
    for (const ModelMarker& m : model_) n += markers_.Visible(frame, m.column);
    return n;
  }

  // Each angle moved by whole turns to the branch nearest `near` (the same rotation about its
  // hinge), then into its range. `near` null: nearest the range's middle, or zero for a hinge
  // without one.
  void Branch(std::vector<double>& angles, const std::vector<double>* near) const {
    for (std::size_t k = 0; k < angles.size(); ++k) {
      const double centre = near                      ? (*near)[k]
                            : std::isfinite(lower_[k]) ? 0.5 * (lower_[k] + upper_[k])
                                                       : 0.0;
      angles[k] = centre + std::remainder(angles[k] - centre, 2 * M_PI);
    }
    Clamp(angles);
  }

  void Clamp(std::vector<double>& angles) const {
    for (std::size_t k = 0; k < angles.size(); ++k) {
      angles[k] = std::clamp(angles[k], lower_[k], upper_[k]);
    }
  }

  // The robust fit from `pose`, held towards `hold`; returns the steps. A start that misses most
  // markers by more than the loss' scale (the frame after a long gap, a first frame started from
  // a poor segment pose) would see them all as outliers and stay where it is, so it first fits
  // with the scale widened to the median miss (the median ignores the few true outliers), then
  // with the scale asked for.
  int Solve(int frame, const std::vector<double>& hold, double hold_m_per_rad, Pose& pose) {
    hold2_ = hold_m_per_rad * hold_m_per_rad;
    Distances(frame, pose, distances_);
    std::vector<double>& seen = seen_;
    seen.clear();
    for (double d : distances_) {
      if (!std::isnan(d)) seen.push_back(d);
    }
    int steps = 0;
    if (!seen.empty()) {
      std::nth_element(seen.begin(), seen.begin() + seen.size() / 2, seen.end());
      const double median = seen[seen.size() / 2];
      if (median > options_.robust_scale_m) steps += Minimize(frame, hold, median, pose);
    }
    return steps + Minimize(frame, hold, options_.robust_scale_m, pose);
  }

  // Levenberg–Marquardt on the Cauchy cost of `scale` from `pose`; returns the steps.
  int Minimize(int frame, const std::vector<double>& hold, double scale, Pose& pose) {
    scale2_ = scale * scale;
    const int h = kinematics_.HingeCount();
    double lambda = 1e-6;
    double cost = Cost(frame, hold, pose);
    int steps = 0;
    double moved_before = 0.0;  // the last accepted step's size
    for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
      BuildNormalEquations(frame, hold, pose);
      bool accepted = false;
      for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
        const int unknowns = static_cast<int>(gradient_.size());
        damped_.topLeftCorner(unknowns, unknowns) = accumulator_.topLeftCorner(unknowns, unknowns);
        damped_.diagonal().head(unknowns) +=
            lambda * (accumulator_.diagonal().head(unknowns).array() + 1e-9).matrix();
        step_ = -gradient_;
        if (!CholeskySolve(unknowns, damped_, step_)) {
          lambda *= 10.0;
          continue;
        }
        const Vector& step = step_;
        Pose& next = next_;
        next.root = SkeletonKinematics::StepRoot(pose.root, step.head<3>(), step.segment<3>(3),
                                                 pose.root.translation);
        next.angles = pose.angles;
        for (int k = 0; k < h; ++k) next.angles[k] += step[6 + k];
        Clamp(next.angles);
        ++steps;
        // A body's size is about a metre, so radians move markers by about as many metres. A
        // step under the tolerance is taken unchecked: whatever it changes of the cost is below
        // what the fit is asked to resolve.
        const double moved = step.norm();
        if (moved < options_.tolerance_m) {
          std::swap(pose, next);
          return steps;
        }
        const double next_cost = Cost(frame, hold, next);
        if (next_cost <= cost) {
          std::swap(pose, next);
          cost = next_cost;
          lambda = std::max(lambda * 0.1, 1e-9);
          accepted = true;
          // Steps shrinking by a ratio q leave about step·q / (1 − q) still to go: under the
          // tolerance, the step that would confirm it is not worth its normal equations.
          const double q = moved_before > 0 ? moved / moved_before : 1.0;
          if (q < 0.5 && moved * q / (1 - q) < options_.tolerance_m) return steps;
          moved_before = moved;
        } else {
          lambda *= 10.0;
        }
      }
      if (!accepted) break;
    }
    return steps;
  }

  // The cost Solve minimises last, at `pose`.
  double FinalCost(int frame, const std::vector<double>& hold, double hold_m_per_rad,
                   const Pose& pose) {
    hold2_ = hold_m_per_rad * hold_m_per_rad;
    scale2_ = options_.robust_scale_m * options_.robust_scale_m;
    return Cost(frame, hold, pose);
  }

  // Moves the root by the mean miss of the visible markers, nothing else: all that one or two
  // markers determine without a guess (a performer walking out of the volume is followed).
  void Follow(int frame, Pose& pose) {
    kinematics_.Pose(pose.root, pose.angles.data(), state_);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const ModelMarker& m : model_) {
      if (!markers_.Visible(frame, m.column)) continue;
      sum += markers_.position(frame, m.column) - state_.segments[m.segment](m.reference);
      ++n;
    }
    if (n > 0) pose.root.translation += sum / n;
  }

  // Distance of each fitted marker from the model at `pose` (NaN where hidden).
  void Distances(int frame, const Pose& pose, std::vector<double>& out) {
    kinematics_.Pose(pose.root, pose.angles.data(), state_);
    out.assign(model_.size(), kNaN);
    for (std::size_t k = 0; k < model_.size(); ++k) {
      const ModelMarker& m = model_[k];
      if (!markers_.Visible(frame, m.column)) continue;
      out[k] = (state_.segments[m.segment](m.reference) - markers_.position(frame, m.column)).norm();
    }
  }

 private:
  double Cost(int frame, const std::vector<double>& hold, const Pose& pose) {
    kinematics_.Pose(pose.root, pose.angles.data(), state_);
    const double s2 = scale2_;
    double cost = 0.0;
    for (const ModelMarker& m : model_) {
      if (!markers_.Visible(frame, m.column)) continue;
      const double d2 =
          (state_.segments[m.segment](m.reference) - markers_.position(frame, m.column))
              .squaredNorm();
      cost += s2 * std::log1p(d2 / s2);
    }
    for (std::size_t k = 0; k < hold.size(); ++k) {
      cost += hold2_ * (pose.angles[k] - hold[k]) * (pose.angles[k] - hold[k]);
    }
    return cost;
  }

  // Gauss–Newton normal equations of the Cauchy loss by iterative reweighting: each marker's
  // rows weighted by ρ'(d²) = 1 / (1 + d²/s²). Every marker moves with the root, whose columns
  // at a marker p are e_c and e_c × a (a = p − pivot): their block needs only the weighted
  // moments Σw, Σw·a and Σw·a·aᵀ, summed once over all markers. A hinge's column is u × (p − q);
  // a marker moves with the hinges of its own chain only (at most 9 of the 33 unknowns), so those
  // rows are added pair by pair into the upper triangle of a fixed-stride accumulator.
  // state_ must be `pose`'s: Minimize only calls this right after Cost posed it.
  void BuildNormalEquations(int frame, const std::vector<double>& hold, const Pose& pose) {
    const int unknowns = static_cast<int>(gradient_.size());
    accumulator_.topLeftCorner(unknowns, unknowns).setZero();
    gradient_.setZero();
    const double s2 = scale2_;
    const Eigen::Vector3d pivot = pose.root.translation;
    double weight = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero(), pull = Eigen::Vector3d::Zero(),
                    twist = Eigen::Vector3d::Zero();
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
    for (const ModelMarker& m : model_) {
      if (!markers_.Visible(frame, m.column)) continue;
      const Eigen::Vector3d p = state_.segments[m.segment](m.reference);
      const Eigen::Vector3d r = p - markers_.position(frame, m.column);
      const double w = 1.0 / (1.0 + r.squaredNorm() / s2);
      const Eigen::Vector3d a = p - pivot;
      const Eigen::Vector3d wa = w * a;
      weight += w;
      moment += wa;
      spread.noalias() += wa * a.transpose();
      pull += w * r;
      twist += wa.cross(r);
      const std::vector<int>& hinges = kinematics_.HingesMoving(m.segment);
      const int k = static_cast<int>(hinges.size());
      for (int c = 0; c < k; ++c) {
        const int hinge = hinges[c];
        columns_[c] = state_.hinge_axes[hinge].cross(p - state_.hinge_points[hinge]);
      }
      for (int c = 0; c < k; ++c) {
        const int i = 6 + hinges[c];
        const Eigen::Vector3d wc = w * columns_[c];
        gradient_[i] += wc.dot(r);
        // Against the root: e_d·wc for the translations, (e_d × a)·wc = e_d·(a × wc) for the
        // turns.
        accumulator_.col(i).head<3>() += wc;
        accumulator_.col(i).segment<3>(3) += a.cross(wc);
        for (int d = c; d < k; ++d) {
          const int j = 6 + hinges[d];
          // A chain's hinges need not be numbered root-first (the neck's may precede the
          // lumbar's): into the upper triangle either way.
          accumulator_(std::min(i, j), std::max(i, j)) += wc.dot(columns_[d]);
        }
      }
    }
    // The root's block: Σw·I; Σw·e_c·(e_d × a) = (e_d × Σw·a)_c; Σw·(e_c × a)·(e_d × a) =
    // tr(Σw·a·aᵀ)·δ_cd − (Σw·a·aᵀ)_cd.
    auto root = accumulator_.topLeftCorner<6, 6>();
    root.topLeftCorner<3, 3>() = weight * Eigen::Matrix3d::Identity();
    for (int d = 0; d < 3; ++d) {
      root.block<3, 1>(0, 3 + d) = Eigen::Vector3d::Unit(d).cross(moment);
    }
    root.bottomRightCorner<3, 3>() = spread.trace() * Eigen::Matrix3d::Identity() - spread;
    gradient_.head<3>() = pull;
    gradient_.segment<3>(3) = twist;
    const double w2 = hold2_;
    for (std::size_t k = 0; k < hold.size(); ++k) {
      accumulator_(6 + k, 6 + k) += w2;
      gradient_[6 + k] += w2 * (pose.angles[k] - hold[k]);
    }
  }

  SkeletonKinematics kinematics_;
  const WorldMarkers& markers_;
  const MarkerIkOptions& options_;
  std::vector<ModelMarker> model_;
  std::vector<double> lower_, upper_;
  KinematicState state_;
  // The normal equations' upper triangle, and its damped copy that CholeskySolve factors.
  Square accumulator_, damped_;
  Vector gradient_, step_;
  Pose next_;
  std::array<Eigen::Vector3d, kMaxUnknowns> columns_;
  double scale2_ = 0.0;
  double hold2_ = 0.0;  // the hold's weight squared, for the frame being solved
  std::vector<double> distances_, seen_;
};

bool Finite(const DualQuaterniond& q) { return q.vector8().allFinite(); }

// The first frame whose starting pose is known and whose markers can fix it.
int FirstStart(const Trajectory& start, const FrameFit& fit, int frames) {
  for (int f = 0; f < frames; ++f) {
    if (Finite(start.root[f]) && fit.VisibleCount(f) >= kMinMarkers) return f;
  }
  for (int f = 0; f < frames; ++f) {
    if (Finite(start.root[f])) return f;
  }
  return 0;
}

std::string FrameList(const std::vector<int>& frames) {
  std::string text;
  const std::size_t shown = std::min<std::size_t>(frames.size(), 5);
  for (std::size_t k = 0; k < shown; ++k) text += (k ? ", " : "") + std::to_string(frames[k]);
  if (frames.size() > shown) text += ", …";
  return text;
}

}  // namespace

void MarkerIkOptions::Validate() const {
  auto positive = [](double value, const char* name) {
    if (!(value > 0) || !std::isfinite(value)) {
      throw InputError(std::string("marker fit: ") + name + " must be positive, got " +
                       std::to_string(value));
    }
  };
  positive(robust_scale_m, "robust_scale_m");
  positive(reject_m, "reject_m");
  positive(hold_m_per_rad, "hold_m_per_rad");
  positive(tolerance_m, "tolerance_m");
  if (!(range_margin_rad >= 0) || !std::isfinite(range_margin_rad)) {
    throw InputError("marker fit: range_margin_rad must be at least 0, got " +
                     std::to_string(range_margin_rad));
  }
  if (max_iterations < 1) {
    throw InputError("marker fit: max_iterations must be at least 1, got " +
                     std::to_string(max_iterations));
  }
}

MarkerIkResult SolveMarkerIk(const Skeleton& skeleton, const WorldMarkers& markers,
                             const Trajectory& start, const MarkerIkOptions& options) {
  options.Validate();
  const int frames = markers.FrameCount();
  if (start.hinges != skeleton.HingeNames() || start.FrameCount() != frames) {
    throw std::invalid_argument(
        "SolveMarkerIk: the starting trajectory's hinges or frames do not match");
  }
  FrameFit fit(skeleton, markers, options);
  const SkeletonKinematics& kinematics = fit.kinematics();
  const int h = kinematics.HingeCount();
  MarkerIkResult out;
  Trajectory& t = out.trajectory;
  t.hinges = start.hinges;
  t.time_s = start.time_s;
  t.root.resize(frames);
  t.angles.assign(static_cast<std::size_t>(frames) * h, kNaN);
  out.rms_m.assign(frames, kNaN);
  out.rejected.assign(skeleton.markers.size(), 0);
  std::vector<std::vector<int>> rejected_frames(skeleton.markers.size());
  std::vector<int> held;

  auto start_pose = [&](int f) {
    Pose pose;
    pose.root = kinematics.RootDisplacement(start.root[f]);
    pose.angles.assign(start.angles.begin() + static_cast<std::ptrdiff_t>(f) * h,
                       start.angles.begin() + static_cast<std::ptrdiff_t>(f + 1) * h);
    for (double& a : pose.angles) a = std::isfinite(a) ? a : 0.0;
    fit.Branch(pose.angles, nullptr);
    return pose;
  };
  std::vector<double> distances;
  // rms distance over the visible markers at `pose`, NaN where none is.
  auto rms_of = [&](int f, const Pose& pose) {
    fit.Distances(f, pose, distances);
    double sum = 0.0;
    int n = 0;
    for (double d : distances) {
      if (!std::isnan(d)) sum += d * d, ++n;
    }
    return n ? std::sqrt(sum / n) : kNaN;
  };
  std::vector<double> hold;
  // Fits frame f from `pose`, the frame before's result; `fitted` false when `pose` is only a
  // start (the segment frames' pose of the first frame), which is then held a tenth as
  // strongly: a guess, not a frame the markers fixed.
  auto solve = [&](int f, Pose& pose, bool fitted) {
    double rms = kNaN;
    const double weight = options.hold_m_per_rad * (fitted ? 1.0 : 0.1);
    if (fit.VisibleCount(f) < kMinMarkers) {
      held.push_back(f);
      fit.Follow(f, pose);
    } else {
      hold = pose.angles;
      out.iterations += fit.Solve(f, hold, weight, pose);
      // Lost (the markers missed by more than the rejection distance): the frame's own
      // segment-frame pose may be nearer than where the frames before led.
      rms = rms_of(f, pose);  // leaves `distances` at the pose
      if (rms > options.reject_m && Finite(start.root[f])) {
        Pose fresh = start_pose(f);
        fit.Branch(fresh.angles, &hold);  // the same turns as the frames before: no 2π step
        out.iterations += fit.Solve(f, hold, weight, fresh);
        if (fit.FinalCost(f, hold, weight, fresh) < fit.FinalCost(f, hold, weight, pose)) {
          pose = std::move(fresh);
        }
        rms = rms_of(f, pose);
      }
    }
    t.root[f] = kinematics.RootPose(pose.root);
    std::copy(pose.angles.begin(), pose.angles.end(),
              t.angles.begin() + static_cast<std::ptrdiff_t>(f) * h);
    if (!held.empty() && held.back() == f) return;  // not fitted: no fit error to speak of
    out.rms_m[f] = rms;
    for (std::size_t k = 0; k < distances.size(); ++k) {
      if (!(distances[k] > options.reject_m)) continue;
      const int marker = fit.SkeletonIndex(k);
      ++out.rejected[marker];
      rejected_frames[marker].push_back(f);
    }
  };

  if (frames > 0) {
    // Forward from the first frame that can start, then back from it to the capture's start.
    const int first = FirstStart(start, fit, frames);
    Pose pose = start_pose(first);
    solve(first, pose, false);
    const Pose at_first = pose;
    for (int f = first + 1; f < frames; ++f) solve(f, pose, true);
    pose = at_first;
    for (int f = first - 1; f >= 0; --f) solve(f, pose, true);
  }

  for (std::size_t m = 0; m < skeleton.markers.size(); ++m) {
    if (out.rejected[m] == 0) continue;
    std::vector<int>& list = rejected_frames[m];
    std::sort(list.begin(), list.end());
    char numbers[96];
    std::snprintf(numbers, sizeof numbers, "%d sample%s farther than %.0f mm from the model",
                  out.rejected[m], out.rejected[m] == 1 ? "" : "s", 1e3 * options.reject_m);
    out.messages.push_back("marker fit: " + skeleton.markers[m].label + ": " + numbers +
                           " after the fit, down-weighted (frames " + FrameList(list) + ")");
  }
  out.held_frames = static_cast<int>(held.size());
  if (!held.empty()) {
    std::sort(held.begin(), held.end());
    out.messages.push_back("marker fit: " + std::to_string(held.size()) + " frame" +
                           (held.size() == 1 ? "" : "s") + " with fewer than " +
                           std::to_string(kMinMarkers) +
                           " visible markers kept the pose of the frame before, moved only to "
                           "follow the markers they saw (frames " +
                           FrameList(held) + ")");
  }
  return out;
}

}  // namespace humsynth::synth
