#include "synthesis/internal/reference_pose.h"

#include <humsynth/synth/synthesis/joint_estimate.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "synthesis/internal/joint_displacement.h"

namespace humsynth::synth::internal {

namespace {

// A rigid joint's correction of its child's reference pose: turn x[0..2] (rotation vector) about
// the joint's centre c, then shift x[3..5].
DualQuaterniond RigidCorrection(const double* x, const Eigen::Vector3d& c) {
  const Eigen::Vector3d turn(x[0], x[1], x[2]), shift(x[3], x[4], x[5]);
  const double angle = turn.norm();
  const Eigen::Quaterniond q = angle > 0
                                   ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, turn / angle))
                                   : Eigen::Quaterniond::Identity();
  return DualQuaterniond::FromRotationTranslation(q, c - q * c + shift);
}

// How many of x's numbers a link owns: its hinges, or 6 for a rigid link (RigidCorrection).
int Unknowns(const ReferenceLink& link) { return link.joint.Dof() ? link.joint.Dof() : 6; }

// K_child of links `from` onward at angles x (all links' hinges, in link order); the earlier
// links' offsets are kept (a link's parent comes before it, so a change of link `from`'s own
// unknowns moves no earlier link).
void ChildOffsets(const std::vector<ReferenceLink>& links, const std::vector<int>& first,
                  const Eigen::VectorXd& x, std::size_t from,
                  std::vector<DualQuaterniond>* offsets) {
  offsets->resize(links.size());
  for (std::size_t j = from; j < links.size(); ++j) {
    const ReferenceLink& link = links[j];
    const DualQuaterniond base =
        link.parent < 0 ? DualQuaterniond::Identity() : (*offsets)[link.parent];
    if (link.joint.Dof() == 0) {
      // A rigid joint: the child's reference pose itself, 6 unknowns (turn, shift) about its
      // centre, so its own and its descendants' markers place it (the thorax: trunk and arms).
      (*offsets)[j] = base * RigidCorrection(&x[first[j]], link.joint.center) * link.offset;
      continue;
    }
    (*offsets)[j] = base * link.joint.Displacement(&x[first[j]]) * link.offset;
  }
}

// Every link's child markers seen at the reference, placed by the offsets, from link `from` on
// (rows `row` onward; the earlier rows of `r` are kept).
void MarkerResiduals(const std::vector<ReferenceLink>& links,
                     const std::vector<DualQuaterniond>& offsets, std::size_t from, std::size_t row,
                     Eigen::VectorXd* r) {
  for (std::size_t j = from; j < links.size(); ++j) {
    const SegmentTrack* child = links[j].child;
    if (!child || child->marker_shape.size() != child->reference_markers.size()) continue;
    for (std::size_t k = 0; k < child->marker_shape.size(); ++k) {
      if (!child->reference_markers[k].allFinite()) continue;
      r->segment<3>(3 * row++) =
          offsets[j].transformPoint(child->marker_shape[k]) - child->reference_markers[k];
    }
  }
}

}  // namespace

std::vector<std::vector<double>> ReferenceAngles(const std::vector<ReferenceLink>& links) {
  std::vector<int> first(links.size(), 0);
  std::vector<std::size_t> first_row(links.size(), 0);  // each link's first marker residual
  int unknowns = 0;
  std::size_t markers = 0;
  for (std::size_t j = 0; j < links.size(); ++j) {
    first[j] = unknowns;
    first_row[j] = markers;
    unknowns += Unknowns(links[j]);
    const SegmentTrack* child = links[j].child;
    if (!child || child->marker_shape.size() != child->reference_markers.size()) continue;
    for (const Eigen::Vector3d& seen : child->reference_markers) markers += seen.allFinite();
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(unknowns);
  if (unknowns > 0 && markers > 0) {
    // Gauss–Newton from θ* = 0 (the reference frame's own estimate): the corrections are that
    // frame's noise, a degree or two, so a few steps converge. Forward differences with a step
    // of 1e-7 rad are exact to ~1e-7 relative here (the model is smooth, curvature ~1; rounding
    // adds 1e-16 / 1e-7): that moves the fixed point, where Jᵀr = 0, by ~1e-7·|r|/|J| ≈ 1e-9
    // rad, and costs half the evaluations of central ones. A damping of 1e-12 m² per rad² keeps
    // hinges no marker constrains (BVH, hidden markers) at zero.
    // Steps below 1e-8 are that shift's noise (on a 1,500-frame dance they went 3e-8, 3e-9,
    // 1e-9, 2e-9 without end), so the fit stops there, ~1e-9 rad from its fixed point at the
    // convergence rate measured there (~0.04).
    // A link's unknowns move only its own and later links' markers, so each difference
    // recomputes those alone (the rest of its column is exactly zero).
    constexpr double kStep = 1e-7, kSmallestStep = 1e-8;
    std::vector<DualQuaterniond> offsets, moved;
    Eigen::VectorXd r(3 * markers), plus_r(3 * markers);
    for (int iteration = 0; iteration < 8; ++iteration) {
      ChildOffsets(links, first, x, 0, &offsets);
      MarkerResiduals(links, offsets, 0, 0, &r);
      Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(r.size(), unknowns);
      for (std::size_t j = 0; j < links.size(); ++j) {
        const Eigen::Index rows = r.size() - 3 * static_cast<Eigen::Index>(first_row[j]);
        for (int u = first[j]; u < first[j] + Unknowns(links[j]); ++u) {
          Eigen::VectorXd plus = x;
          plus[u] += kStep;
          moved = offsets;
          ChildOffsets(links, first, plus, j, &moved);
          MarkerResiduals(links, moved, j, first_row[j], &plus_r);
          jac.col(u).tail(rows) = (plus_r.tail(rows) - r.tail(rows)) / kStep;
        }
      }
      Eigen::MatrixXd normal = jac.transpose() * jac;
      normal.diagonal().array() += 1e-12;
      const Eigen::VectorXd step = normal.ldlt().solve(-jac.transpose() * r);
      if (!step.allFinite()) {
        x.setZero();
        break;
      }
      x += step;
      if (step.norm() < kSmallestStep) break;
    }
  }
  std::vector<std::vector<double>> out(links.size());
  for (std::size_t j = 0; j < links.size(); ++j) {
    out[j].assign(x.data() + first[j], x.data() + first[j] + Unknowns(links[j]));
  }
  return out;
}

void MoveAngleZero(const std::vector<double>& theta_star, Joint& joint, std::vector<double>& angles,
                   DualQuaterniond& offset) {
  const int dof = joint.Dof();
  if (dof == 0 && theta_star.size() == 6) {
    offset = RigidCorrection(theta_star.data(), joint.center) * offset;
    return;
  }
  if (static_cast<int>(theta_star.size()) != dof || dof == 0) return;
  if (joint.type == JointType::kSpherical) {
    // Turning each axis by the hinges before it would leave an S triad non-orthogonal (g1·g3 ≠ 0
    // once θ2* ≠ 0), which docs/file-formats.md forbids and which brings gimbal lock near. Instead
    // the whole triad turns by J(θ*)'s rotation r and every sample's angles are decomposed afresh
    // on it: J'(θ')·J(θ*) = J(θ) needs J' to make the turn R(θ)·r⁻¹ about the same centre, which an
    // S joint always can (EstimateAngles is exact for S).
    const DualQuaterniond star = joint.Displacement(theta_star.data());
    offset = star * offset;
    const Joint before = joint;
    const Eigen::Quaterniond r = star.rotation();
    for (Eigen::Vector3d& g : joint.axes) g = (r * g).normalized();
    for (std::size_t i = 0; i + 3 <= angles.size(); i += 3) {
      const Eigen::Quaterniond turn = before.Displacement(&angles[i]).rotation() * r.conjugate();
      double fresh[3];
      EstimateAngles(joint, turn, fresh);
      for (int k = 0; k < 3; ++k) {
        // Continuity: stay within π of the sample before (no 2π jumps).
        if (i >= 3) fresh[k] += 2 * M_PI * std::round((angles[i - 3 + k] - fresh[k]) / (2 * M_PI));
        angles[i + k] = fresh[k];
      }
    }
    return;
  }
  offset = joint.Displacement(theta_star.data()) * offset;
  Eigen::Quaterniond turn = Eigen::Quaterniond::Identity();
  for (int k = 0; k < dof; ++k) {
    const Eigen::Vector3d g = joint.axes[k];
    joint.axes[k] = (turn * g).normalized();
    turn = turn * Eigen::Quaterniond(Eigen::AngleAxisd(theta_star[k], g));
  }
  for (std::size_t i = 0; i < angles.size(); ++i) angles[i] -= theta_star[i % dof];
}

}  // namespace humsynth::synth::internal
