#include <humsynth/synth/analysis/skeleton_comparison.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

namespace humsynth::synth {

namespace {

// true segment frame ← found segment frame, from every frame both track: the found frame is
// defined by the reference frame's noisy markers, so it sits a constant small turn off the true
// one, and the mean of T_f⁻¹·F_f over n frames knows that turn to per-frame noise / √n.
std::optional<Eigen::Quaterniond> FrameAlignment(const SegmentTrack& found,
                                                 const SegmentTrack& truth) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  const std::size_t frames = std::min(found.pose.size(), truth.pose.size());
  for (std::size_t f = 0; f < frames; ++f) {
    if (!found.tracked[f] || !truth.tracked[f]) continue;
    const Eigen::Quaterniond d = truth.pose[f].rotation().conjugate() * found.pose[f].rotation();
    // q and −q are one turn: add each on the side of the sum so far.
    sum += (sum.dot(d.coeffs()) < 0 ? -1.0 : 1.0) * d.coeffs();
  }
  if (sum.squaredNorm() == 0) return std::nullopt;
  return Eigen::Quaterniond(sum.normalized());
}

}  // namespace

double LineDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& g) {
  return (p - c).cross(g.normalized()).norm();
}

double AxisAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));
}

std::vector<JointDeviation> CompareToTruth(const Skeleton& found, const SegmentFrames& found_frames,
                                           const Skeleton& truth,
                                           const SegmentFrames& true_frames) {
  if (found.reference_frame != truth.reference_frame) {
    throw std::invalid_argument("CompareToTruth: the skeletons' reference frames differ (" +
                                std::to_string(found.reference_frame) + " and " +
                                std::to_string(truth.reference_frame) + ")");
  }
  if (found_frames.frame_count != true_frames.frame_count) {
    throw std::invalid_argument("CompareToTruth: the segment frames are of different captures");
  }
  const int reference = truth.reference_frame;
  // Each segment's alignment once: a segment is the parent of one joint and the child of another.
  std::map<std::string, std::optional<Eigen::Quaterniond>> alignments;
  // The found axis direction carried into the true segment frame, against the true one there.
  auto in_segment = [&](const std::string& segment, const Eigen::Vector3d& found_axis,
                        const Eigen::Vector3d& true_axis) {
    const SegmentTrack* f = found_frames.find(segment);
    const SegmentTrack* t = true_frames.find(segment);
    const auto site = found.frame_sites.find(segment);
    if (!f || !t || site == found.frame_sites.end() || !t->tracked[reference]) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    auto known = alignments.find(segment);
    if (known == alignments.end())
      known = alignments.emplace(segment, FrameAlignment(*f, *t)).first;
    const std::optional<Eigen::Quaterniond>& align = known->second;
    if (!align) return std::numeric_limits<double>::quiet_NaN();
    return AxisAngle(*align * (site->second.rotation().conjugate() * found_axis),
                     t->pose[reference].rotation().conjugate() * true_axis);
  };
  std::vector<JointDeviation> out;
  for (const SkeletonJoint& joint : found.joints) {
    const SkeletonJoint* t = truth.find(joint.name);
    if (!t || t->type != joint.type) continue;
    JointDeviation d;
    d.joint = joint.name;
    d.type = joint.type;
    if (joint.type == JointType::kRevolute) {
      d.centre_m = LineDistance(t->center, joint.center, joint.axes[0]);
    } else if (joint.type != JointType::kRigid) {
      d.centre_m = (joint.center - t->center).norm();
    }
    if (joint.type == JointType::kRevolute || joint.type == JointType::kUniversal) {
      for (std::size_t k = 0; k < joint.axes.size() && k < t->axes.size(); ++k) {
        d.axes_world_rad.push_back(AxisAngle(joint.axes[k], t->axes[k]));
        // g2 of a T joint turns with the child; an R axis and g1 are fixed in the parent.
        const std::string& segment = k == 1 ? joint.child : joint.parent;
        d.axes_segment_rad.push_back(in_segment(segment, joint.axes[k], t->axes[k]));
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

WorstDeviations Worst(const std::vector<JointDeviation>& deviations) {
  WorstDeviations w;
  for (const JointDeviation& d : deviations) {
    if (d.type == JointType::kSpherical) w.s_centre_m = std::max(w.s_centre_m, d.centre_m);
    const bool r = d.type == JointType::kRevolute;
    double& world = r ? w.r_world_rad : w.t_world_rad;
    double& segment = r ? w.r_segment_rad : w.t_segment_rad;
    for (double a : d.axes_world_rad) world = std::max(world, a);
    for (double a : d.axes_segment_rad) {
      if (std::isnan(a)) {
        ++w.segment_unknown;
      } else {
        segment = std::max(segment, a);
      }
    }
  }
  return w;
}

}  // namespace humsynth::synth
