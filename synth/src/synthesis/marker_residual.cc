#include "synthesis/internal/marker_residual.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace humsynth::synth::internal {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The longest chain of joints with unknowns: pelvis – hip – knee – ankle, or thorax – shoulder –
// elbow – wrist below a rigid lumbar; a custom topology may make the lumbar and neck move too.
constexpr int kMaxChain = 8;

}  // namespace

int JointBlockSize(JointType type) {
  switch (type) {
    case JointType::kSpherical:
      return 3;
    case JointType::kUniversal:
    case JointType::kRevolute:
      return 6;
    case JointType::kRigid:
      break;
  }
  return 0;
}

Eigen::Matrix3d RotationExp(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + Skew(phi);
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  const Eigen::Matrix3d k = Skew(phi);
  // J_l = I + (1 − cos θ)/θ²·[φ]× + (θ − sin θ)/θ³·[φ]×²; below 1e-4 rad the series to θ²
  // (1/2 − θ²/24, 1/6 − θ²/120) is exact to double precision.
  double a, b;
  if (angle < 1e-4) {
    const double t2 = angle * angle;
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    a = (1.0 - std::cos(angle)) / (angle * angle);
    b = (angle - std::sin(angle)) / (angle * angle * angle);
  }
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

RefinementModel::RefinementModel(const Skeleton& skeleton) {
  for (const SegmentDef& s : skeleton.segments) segments_.push_back(s.name);
  if (segments_.empty()) throw std::invalid_argument("RefinementModel: no segments");
  chains_.assign(segments_.size(), {});
  segment_limbs_.assign(segments_.size(), -1);
  std::vector<bool> placed(segments_.size(), false);
  placed[0] = true;
  for (const SkeletonJoint& joint : skeleton.joints) {
    Link link;
    link.parent = SegmentIndex(joint.parent);
    link.child = SegmentIndex(joint.child);
    if (link.parent < 0 || link.child < 0 || !placed[link.parent]) {
      throw std::invalid_argument("RefinementModel: joint " + joint.name +
                                  " joins a segment not placed before it");
    }
    placed[link.child] = true;
    link.type = joint.type;
    link.centre = joint.center;
    link.axes = joint.axes;
    link.first_hinge = hinge_count_;
    hinge_count_ += static_cast<int>(joint.axes.size());
    const int index = static_cast<int>(links_.size());
    chains_[link.child] = chains_[link.parent];
    link.limb = segment_limbs_[link.parent];
    if (link.type != JointType::kRigid) {
      chains_[link.child].push_back(index);
      if (link.limb < 0) {
        link.limb = static_cast<int>(limbs_.size());
        limbs_.emplace_back();
      }
      link.limb_offset = static_cast<int>(limbs_[link.limb].size());
      for (std::size_t k = 0; k < link.axes.size(); ++k) {
        limbs_[link.limb].push_back(link.first_hinge + static_cast<int>(k));
      }
    }
    segment_limbs_[link.child] = link.limb;
    if (static_cast<int>(chains_[link.child].size()) > kMaxChain) {
      throw std::invalid_argument("RefinementModel: more than 8 moving joints above " +
                                  joint.child);
    }
    links_.push_back(std::move(link));
  }
}

int RefinementModel::SegmentIndex(std::string_view name) const {
  for (std::size_t s = 0; s < segments_.size(); ++s) {
    if (segments_[s] == name) return static_cast<int>(s);
  }
  return -1;
}

SegmentMarkersResidual::SegmentMarkersResidual(const RefinementModel& model, int segment,
                                               int markers, const Eigen::Matrix3d& root_start,
                                               std::vector<Seen> seen)
    : model_(model),
      segment_(segment),
      limb_(model.LimbOf(segment)),
      markers_(markers),
      root_start_(root_start),
      seen_(std::move(seen)) {
  if (seen_.empty() || seen_.size() > kMostMarkers) {
    throw std::invalid_argument("SegmentMarkersResidual: 1 to 16 markers, got " +
                                std::to_string(seen_.size()));
  }
  set_num_residuals(3 * static_cast<int>(seen_.size()));
  std::vector<int32_t>& sizes = *mutable_parameter_block_sizes();
  sizes.push_back(6);
  if (limb_ >= 0) sizes.push_back(static_cast<int32_t>(model.LimbHinges(limb_).size()));
  sizes.push_back(3 * markers);
  for (int j : model.Chain(segment)) sizes.push_back(JointBlockSize(model.link(j).type));
}

bool SegmentMarkersResidual::Evaluate(double const* const* parameters, double* residuals,
                                      double** jacobians) const {
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int marker_block = limb_ >= 0 ? 2 : 1;  // the markers' p_ref; the joints' follow
  const double* theta = limb_ >= 0 ? parameters[1] : nullptr;
  const Eigen::Map<const Eigen::Vector3d> omega(parameters[0]), root_t(parameters[0] + 3);
  const std::vector<int>& chain = model_.Chain(segment_);
  const int rows = 3 * static_cast<int>(seen_.size());

  // Each joint's state as the chain passes it: its parent's displacement, its own rotation, its
  // structure, and its hinges' world lines.
  struct Passed {
    Eigen::Matrix3d parent_rotation;
    Eigen::Vector3d parent_translation;
    Eigen::Matrix3d rotation;  // R_J
    Eigen::Vector3d centre;
    Eigen::Vector3d phi;
    std::array<Eigen::Vector3d, 3> hinge_axes;  // world, at this configuration
  };
  std::array<Passed, kMaxChain> passed;
  Eigen::Matrix3d rotation = RotationExp(omega) * root_start_;
  Eigen::Vector3d translation = root_t;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const RefinementModel::Link& link = model_.link(chain[i]);
    const double* block = parameters[marker_block + 1 + i];
    Passed& at = passed[i];
    at.parent_rotation = rotation;
    at.parent_translation = translation;
    at.centre = Eigen::Map<const Eigen::Vector3d>(block);
    at.phi = link.type == JointType::kSpherical ? Eigen::Vector3d::Zero()
                                                : Eigen::Vector3d(block[3], block[4], block[5]);
    const Eigen::Matrix3d turn_axes = RotationExp(at.phi);
    // The hinges act nearest the parent first, so hinge k's line is turned by those before it.
    Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
    for (std::size_t k = 0; k < link.axes.size(); ++k) {
      const Eigen::Vector3d g = turn_axes * link.axes[k];
      at.hinge_axes[k] = rotation * (turn * g);
      turn = turn * Eigen::AngleAxisd(theta[link.limb_offset + k], g).toRotationMatrix();
    }
    at.rotation = turn;
    translation = rotation * (at.centre - turn * at.centre) + translation;
    rotation = rotation * turn;
  }

  std::array<Eigen::Vector3d, kMostMarkers> points;
  for (std::size_t m = 0; m < seen_.size(); ++m) {
    const Eigen::Map<const Eigen::Vector3d> p_ref(parameters[marker_block] + 3 * seen_[m].slot);
    points[m] = rotation * p_ref + translation;
    Eigen::Map<Eigen::Vector3d>(residuals + 3 * m) = points[m] - seen_[m].captured;
  }
  if (!jacobians) return true;

  if (jacobians[0]) {
    Eigen::Map<Rows> d(jacobians[0], rows, 6);
    const Eigen::Matrix3d left = LeftJacobian(omega);
    for (std::size_t m = 0; m < seen_.size(); ++m) {
      d.block<3, 3>(3 * m, 0) = -Skew(points[m] - root_t) * left;
      d.block<3, 3>(3 * m, 3).setIdentity();
    }
  }
  if (limb_ >= 0 && jacobians[1]) {
    const int size = static_cast<int>(model_.LimbHinges(limb_).size());
    Eigen::Map<Rows> d(jacobians[1], rows, size);
    d.setZero();  // the limb's hinges below the segment do not move it
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const RefinementModel::Link& link = model_.link(chain[i]);
      const Passed& at = passed[i];
      const Eigen::Vector3d pivot = at.parent_rotation * at.centre + at.parent_translation;
      for (std::size_t k = 0; k < link.axes.size(); ++k) {
        for (std::size_t m = 0; m < seen_.size(); ++m) {
          d.block<3, 1>(3 * m, link.limb_offset + k) = at.hinge_axes[k].cross(points[m] - pivot);
        }
      }
    }
  }
  if (jacobians[marker_block]) {
    Eigen::Map<Rows> d(jacobians[marker_block], rows, 3 * markers_);
    d.setZero();
    for (std::size_t m = 0; m < seen_.size(); ++m) {
      d.block<3, 3>(3 * m, 3 * seen_[m].slot) = rotation;
    }
  }
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (!jacobians[marker_block + 1 + i]) continue;
    const RefinementModel::Link& link = model_.link(chain[i]);
    const Passed& at = passed[i];
    Eigen::Map<Rows> d(jacobians[marker_block + 1 + i], rows, JointBlockSize(link.type));
    const Eigen::Matrix3d centre = at.parent_rotation * (Eigen::Matrix3d::Identity() - at.rotation);
    const Eigen::Matrix3d left =
        link.type == JointType::kSpherical ? Eigen::Matrix3d::Zero() : LeftJacobian(at.phi);
    for (std::size_t m = 0; m < seen_.size(); ++m) {
      d.block<3, 3>(3 * m, 0) = centre;
      if (link.type == JointType::kSpherical) continue;
      // The point before this joint acts, x, relative to the centre: R_J·(x − c) is where the
      // joint puts it, R_parentᵀ·(p − t_parent) − c.
      const Eigen::Vector3d moved =
          at.parent_rotation.transpose() * (points[m] - at.parent_translation) - at.centre;
      const Eigen::Vector3d before = at.rotation.transpose() * moved;
      d.block<3, 3>(3 * m, 3) =
          at.parent_rotation * (at.rotation * Skew(before) - Skew(moved)) * left;
    }
  }
  return true;
}

std::vector<int> SelectRefinementFrames(const std::vector<int>& visible,
                                        const std::vector<bool>& usable,
                                        const std::vector<double>& angles, int hinges, int count,
                                        int first) {
  const int n = static_cast<int>(visible.size());
  int most = 0;
  for (int f = 0; f < n; ++f) {
    if (usable[f]) most = std::max(most, visible[f]);
  }
  std::vector<int> candidates;
  for (int f = 0; f < n; ++f) {
    if (usable[f] && visible[f] > 0 && 10 * visible[f] >= 9 * most) candidates.push_back(f);
  }
  if (static_cast<int>(candidates.size()) < count) {
    candidates.clear();
    for (int f = 0; f < n; ++f) {
      if (usable[f] && visible[f] > 0) candidates.push_back(f);
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [&](int a, int b) { return visible[a] > visible[b]; });
    if (static_cast<int>(candidates.size()) > count) candidates.resize(count);
    std::sort(candidates.begin(), candidates.end());
  }
  const bool pinned = first >= 0 && first < n && usable[first];
  if (pinned && !std::binary_search(candidates.begin(), candidates.end(), first)) {
    candidates.insert(std::lower_bound(candidates.begin(), candidates.end(), first), first);
  }
  if (static_cast<int>(candidates.size()) <= count) return candidates;
  // A long capture's candidates thinned to every k-th, 8,000 at most: the sampling's cost stays
  // that of a short capture, and neighbouring frames add no spread.
  constexpr std::size_t kMostCandidates = 8000;
  if (candidates.size() > kMostCandidates) {
    std::vector<int> thinned;
    const double step = double(candidates.size()) / kMostCandidates;
    for (std::size_t k = 0; k < kMostCandidates; ++k) {
      thinned.push_back(candidates[static_cast<std::size_t>(k * step)]);
    }
    if (pinned && !std::binary_search(thinned.begin(), thinned.end(), first)) {
      thinned.insert(std::lower_bound(thinned.begin(), thinned.end(), first), first);
    }
    candidates = std::move(thinned);
  }
  auto distance = [&](int a, int b) {
    double sum = 0.0;
    for (int h = 0; h < hinges; ++h) {
      const double d = angles[std::size_t(a) * hinges + h] - angles[std::size_t(b) * hinges + h];
      sum += d * d;
    }
    return sum;
  };
  std::size_t next = 0;
  for (std::size_t c = 1; c < candidates.size(); ++c) {
    if (pinned ? candidates[c] == first : visible[candidates[c]] > visible[candidates[next]]) {
      next = c;
    }
  }
  std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::infinity());
  std::vector<int> chosen;
  for (int k = 0; k < count; ++k) {
    chosen.push_back(candidates[next]);
    const int taken = candidates[next];
    nearest[next] = -std::numeric_limits<double>::infinity();  // never chosen twice
    std::size_t farthest = 0;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      nearest[c] = std::min(nearest[c], distance(candidates[c], taken));
      if (nearest[c] > nearest[farthest]) farthest = c;
    }
    next = farthest;
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

}  // namespace humsynth::synth::internal
