#include <humsynth/synth/synthesis/joint_estimate.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "synthesis/internal/gimbal_margin.h"

namespace humsynth::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Directions whose share of the motion's rotation is below this (in sin²(θ/2) terms, relative to
// the strongest) are treated as undetermined and taken from the prior.
constexpr double kRankRatio = 1e-3;
// Enough samples for a triad choice or an axis estimate; more only cost time.
constexpr std::size_t kMaxSamples = 4000;

std::size_t Stride(std::size_t n) { return std::max<std::size_t>(1, n / kMaxSamples); }

// Rotation r with the sign that makes its scalar part non-negative (the shorter way round).
Eigen::Quaterniond Shortest(const Eigen::Quaterniond& r) {
  return r.w() < 0 ? Eigen::Quaterniond(-r.w(), -r.x(), -r.y(), -r.z()) : r;
}

Eigen::Matrix3d Frame(const std::vector<Eigen::Vector3d>& axes) {
  Eigen::Matrix3d f;
  f << axes[0], axes[1], axes[2];
  return f;
}

// Intrinsic x-y-z Euler angles of a local rotation matrix: R = Rx(a)·Ry(b)·Rz(c).
Eigen::Vector3d EulerXyz(const Eigen::Matrix3d& r) {
  return {std::atan2(-r(1, 2), r(2, 2)), std::atan2(r(0, 2), std::hypot(r(0, 0), r(0, 1))),
          std::atan2(-r(0, 1), r(0, 0))};
}

}  // namespace

std::string TooFewSamplesMessage(const std::string& name, const std::string& parent,
                                 const std::string& child, const JointMotion& motion) {
  if (motion.relative.size() >= 3) return {};
  return name + ": left out, " + parent + " and " + child + " are tracked together in only " +
         std::to_string(motion.relative.size()) + " frames";
}

JointMotion RelativeJointMotion(const SegmentFrames& frames, const std::string& parent,
                                const std::string& child) {
  const SegmentTrack* p = frames.find(parent);
  const SegmentTrack* c = frames.find(child);
  if (!p || !c) {
    throw std::invalid_argument("joint between '" + parent + "' and '" + child +
                                "': segment not tracked");
  }
  JointMotion motion;
  const int ref = frames.reference_frame;
  const DualQuaterniond p_ref_inv = p->pose[ref].conjugate();
  const DualQuaterniond c_ref_inv = c->pose[ref].conjugate();
  motion.parent_origin = p->pose[ref].translation();
  motion.child_origin = c->pose[ref].translation();
  motion.reference_frame = ref;
  for (int f = 0; f < frames.frame_count; ++f) {
    if (!p->tracked[f] || !c->tracked[f]) continue;
    const DualQuaterniond pp = p->pose[f] * p_ref_inv;
    const DualQuaterniond pc = c->pose[f] * c_ref_inv;
    motion.frames.push_back(f);
    motion.relative.push_back(pp.conjugate() * pc);
  }
  return motion;
}

Eigen::Vector3d EstimateCentre(const std::vector<DualQuaterniond>& relative,
                               const Eigen::Vector3d& prior) {
  // A rotation about c has dual part (0, c × v): v × d = (|v|² I − v vᵀ) c for each sample.
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const DualQuaterniond& x : relative) {
    const bool flip = x.real().w() < 0;
    const Eigen::Vector3d v = flip ? Eigen::Vector3d(-x.real().vec()) : x.real().vec();
    const Eigen::Vector3d d = flip ? Eigen::Vector3d(-x.dual().vec()) : x.dual().vec();
    m += v.squaredNorm() * Eigen::Matrix3d::Identity() - v * v.transpose();
    rhs += v.cross(d);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  const double top = eig.eigenvalues()[2];
  if (!(top > 0)) return prior;
  // Solve in the eigenbasis; undetermined directions keep the prior's coordinate.
  Eigen::Vector3d c = prior;
  const Eigen::Vector3d residual = rhs - m * prior;
  for (int k = 0; k < 3; ++k) {
    const double lambda = eig.eigenvalues()[k];
    if (lambda > kRankRatio * top) {
      const Eigen::Vector3d u = eig.eigenvectors().col(k);
      c += u * (u.dot(residual) / lambda);
    }
  }
  return c;
}

Eigen::Vector3d EstimateRevoluteAxis(const std::vector<DualQuaterniond>& relative) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  const std::size_t stride = Stride(relative.size());
  for (std::size_t i = 0; i < relative.size(); i += stride) {
    const Eigen::Vector3d v = relative[i].real().vec();
    m += v * v.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  Eigen::Vector3d g = eig.eigenvectors().col(2);
  double mean = 0.0;
  for (std::size_t i = 0; i < relative.size(); i += stride) {
    const Eigen::Quaterniond r = Shortest(relative[i].real());
    mean += std::atan2(r.vec().dot(g), r.w());
  }
  return mean < 0 ? Eigen::Vector3d(-g) : g;
}

std::array<Eigen::Vector3d, 2> EstimateUniversalAxes(const std::vector<DualQuaterniond>& relative) {
  // g1ᵀ·R^i·g2 = ⟨R^i, G⟩ = 0 for the rank-one G = g1·g2ᵀ: G spans the null space of the rows
  // vec(R^i). In the axes' own frame R = Rx(θ1)·Ry(θ2) has eight independent entries and a zero
  // at (0, 1), so for motion about both axes that null space is one-dimensional. Linear, no
  // iteration, no local minima; the two axes are G's singular vectors.
  Eigen::Matrix<double, 9, 9> ata = Eigen::Matrix<double, 9, 9>::Zero();
  const std::size_t stride = Stride(relative.size());
  std::vector<Eigen::Matrix3d> rotations;
  for (std::size_t i = 0; i < relative.size(); i += stride) {
    const Eigen::Matrix3d r = relative[i].real().normalized().toRotationMatrix();
    rotations.push_back(r);
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> row(r.data());
    ata += row * row.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(ata);
  // When one hinge barely moves the null space is nearly many-dimensional and noise picks a
  // wrong null vector (seen: 89° off on a knee with 0.5 rad of tibial rotation). So the two
  // smallest null vectors and a principal-axis estimate (g1 the dominant turn seen from the
  // parent, g2 the dominant turn left in the child once g1's is taken out) all compete, and the
  // one whose hinges reproduce the rotations best wins.
  std::vector<std::array<Eigen::Vector3d, 2>> candidates;
  for (int column = 0; column < 2; ++column) {
    const Eigen::Matrix<double, 9, 1> null = eig.eigenvectors().col(column);
    const Eigen::Map<const Eigen::Matrix3d> g(null.data());
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(g, Eigen::ComputeFullU | Eigen::ComputeFullV);
    candidates.push_back({svd.matrixU().col(0), svd.matrixV().col(0)});
  }
  {
    const Eigen::Vector3d g1 = EstimateRevoluteAxis(relative);
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
    for (const Eigen::Matrix3d& r : rotations) {
      const Eigen::Quaterniond q(r);
      const double theta1 = 2 * std::atan2(q.vec().dot(g1), q.w());
      const Eigen::Quaterniond rest =
          Eigen::Quaterniond(Eigen::AngleAxisd(-theta1, g1)) * q;  // ≈ R2 seen in the parent
      spread += rest.vec() * rest.vec().transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(spread);
    candidates.push_back({g1, principal.eigenvectors().col(2)});
  }
  std::array<Eigen::Vector3d, 2> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
  double best = std::numeric_limits<double>::infinity();
  for (std::array<Eigen::Vector3d, 2>& c : candidates) {
    c[0].normalize();
    c[1] = (c[1] - c[1].dot(c[0]) * c[0]).normalized();
    if (!c[0].allFinite() || !c[1].allFinite()) continue;
    const Joint probe{"", JointType::kUniversal, Eigen::Vector3d::Zero(), {c[0], c[1]}};
    double misfit = 0.0;
    for (const Eigen::Matrix3d& r : rotations) {
      const Eigen::Quaterniond q(r);
      double a[2];
      EstimateAngles(probe, q, a);
      const Eigen::Quaterniond model = probe.Displacement(a).rotation();
      misfit += 1.0 - std::abs(model.coeffs().dot(q.coeffs()));
    }
    if (misfit < best) best = misfit, axes = c;
  }
  // Sign each axis so the mean angle about it is positive, as for a revolute joint.
  const Joint probe{"", JointType::kUniversal, Eigen::Vector3d::Zero(), {axes[0], axes[1]}};
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Matrix3d& r : rotations) {
    double a[2];
    EstimateAngles(probe, Eigen::Quaterniond(r), a);
    mean += Eigen::Vector2d(a[0], a[1]);
  }
  if (mean[0] < 0) axes[0] = -axes[0];
  if (mean[1] < 0) axes[1] = -axes[1];
  return axes;
}

std::vector<Eigen::Vector3d> ChooseSphericalTriad(const std::vector<DualQuaterniond>& relative,
                                                  double* margin_rad) {
  std::vector<Eigen::Matrix3d> rotations;
  const std::size_t stride = Stride(relative.size());
  for (std::size_t i = 0; i < relative.size(); i += stride) {
    rotations.push_back(relative[i].real().normalized().toRotationMatrix());
  }
  // Candidate bases: the world axes and the principal axes of the rotation vectors; in each,
  // every ordered choice of (g1, g2) with signs, g3 = g1 × g2 (the 24 proper axis frames).
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const DualQuaterniond& x : relative) spread += x.real().vec() * x.real().vec().transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(spread);
  Eigen::Matrix3d principal = eig.eigenvectors();
  if (principal.determinant() < 0) principal.col(0) = -principal.col(0);
  std::vector<Eigen::Vector3d> best;
  double best_worst = std::numeric_limits<double>::infinity();
  for (const Eigen::Matrix3d& base : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), principal}) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        if (a == b) continue;
        for (const double sa : {1.0, -1.0}) {
          for (const double sb : {1.0, -1.0}) {
            const Eigen::Vector3d g1 = sa * base.col(a);
            const Eigen::Vector3d g2 = sb * base.col(b);
            const std::vector<Eigen::Vector3d> triad = {g1, g2, g1.cross(g2)};
            // The middle angle of the decomposition is asin of the local rotation's (0, 2)
            // entry, g1ᵀ·R·g3: compare that entry, which orders the angles alike.
            double worst = 0.0;
            for (const Eigen::Matrix3d& r : rotations) {
              worst = std::max(worst, std::abs(g1.dot(r * triad[2])));
              if (worst >= best_worst) break;
            }
            if (worst < best_worst) best_worst = worst, best = triad;
          }
        }
      }
    }
  }
  if (margin_rad) *margin_rad = kPi / 2 - std::asin(std::min(best_worst, 1.0));
  return best;
}

void EstimateAngles(const Joint& joint, const Eigen::Quaterniond& r, double* angles) {
  switch (joint.type) {
    case JointType::kRevolute: {
      const Eigen::Quaterniond s = Shortest(r);
      angles[0] = 2 * std::atan2(s.vec().dot(joint.axes[0]), s.w());
      return;
    }
    case JointType::kUniversal: {
      const std::vector<Eigen::Vector3d> triad = {joint.axes[0], joint.axes[1],
                                                  joint.axes[0].cross(joint.axes[1])};
      const Eigen::Matrix3d f = Frame(triad);
      // Local rotation Rx(θ1)·Ry(θ2): row 0 is (cos θ2, 0, sin θ2), column 1 (0, cos θ1, sin θ1).
      const Eigen::Matrix3d local = f.transpose() * r.normalized().toRotationMatrix() * f;
      angles[0] = std::atan2(local(2, 1), local(1, 1));
      angles[1] = std::atan2(local(0, 2), local(0, 0));
      return;
    }
    case JointType::kSpherical: {
      const Eigen::Matrix3d f = Frame(joint.axes);
      const Eigen::Vector3d e = EulerXyz(f.transpose() * r.normalized().toRotationMatrix() * f);
      angles[0] = e[0], angles[1] = e[1], angles[2] = e[2];
      return;
    }
    case JointType::kRigid:
      return;
  }
}

JointEstimate EstimateJoint(const std::string& name, JointType type, const JointMotion& motion,
                            std::size_t structure_samples) {
  JointEstimate estimate;
  estimate.joint.name = name;
  estimate.joint.type = type;
  const Eigen::Vector3d prior = 0.5 * (motion.parent_origin + motion.child_origin);
  std::vector<DualQuaterniond> spread;
  if (structure_samples > 0 && motion.relative.size() > structure_samples) {
    const std::size_t stride = (motion.relative.size() + structure_samples - 1) / structure_samples;
    for (std::size_t i = 0; i < motion.relative.size(); i += stride) {
      spread.push_back(motion.relative[i]);
    }
  }
  const std::vector<DualQuaterniond>& relative = spread.empty() ? motion.relative : spread;
  switch (type) {
    case JointType::kSpherical:
      estimate.joint.axes = ChooseSphericalTriad(relative);
      break;
    case JointType::kUniversal: {
      const auto axes = EstimateUniversalAxes(relative);
      estimate.joint.axes = {axes[0], axes[1]};
      break;
    }
    case JointType::kRevolute:
      estimate.joint.axes = {EstimateRevoluteAxis(relative)};
      break;
    case JointType::kRigid:
      break;
  }
  estimate.joint.center = type == JointType::kRigid ? prior : EstimateCentre(relative, prior);
  const int dof = estimate.joint.Dof();
  estimate.angles.resize(motion.relative.size() * dof);
  if (dof == 0) return estimate;  // a rigid joint has no angles (and &angles[0] would be UB)
  for (std::size_t i = 0; i < motion.relative.size(); ++i) {
    EstimateAngles(estimate.joint, motion.relative[i].real(), &estimate.angles[i * dof]);
    // Continuity: each hinge stays within π of its previous value (no 2π jumps).
    if (i == 0) continue;
    for (int k = 0; k < dof; ++k) {
      double& a = estimate.angles[i * dof + k];
      const double previous = estimate.angles[(i - 1) * dof + k];
      a += 2 * kPi * std::round((previous - a) / (2 * kPi));
    }
  }
  if (type == JointType::kSpherical) {
    // How close the triad comes to gimbal lock is every sample's to say, not only those it was
    // chosen on (a subset, or ChooseSphericalTriad's own stride past 4,000).
    estimate.gimbal_margin_rad = internal::GimbalMargin(estimate.angles);
  }
  return estimate;
}

}  // namespace humsynth::synth
