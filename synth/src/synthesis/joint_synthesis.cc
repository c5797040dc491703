#include <ceres/ceres.h>
#include <ceres/line_manifold.h>
#include <ceres/rotation.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/synthesis/joint_ik.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <type_traits>

#include "synthesis/internal/convergence_callback.h"
#include "synthesis/internal/projected_samples_cost.h"
#include "synthesis/internal/sample_block_cost.h"

namespace humsynth::synth {
namespace {

using internal::ConvergenceCallback;

using Clock = std::chrono::steady_clock;

template <typename T>
Vector3<T> Cast(const Eigen::Vector3d& v) {
  return v.cast<T>();
}

// The child's constant offset K (local coordinates) from the rotation vector ω it turns by and
// its translation k[3..5]. Only the part of the turn the angles cannot absorb is kept (see
// OffsetRotation): the rest would be a gauge freedom that lets the axes drift, e.g. a T joint's
// turn of K about g1 trades one for one against g2 turning about g1.
template <typename T>
DualQuaternion<T> Offset(const Vector3<T>& omega, const T* k) {
  T q[4];
  ceres::AngleAxisToQuaternion(omega.data(), q);
  return DualQuaternion<T>::FromRotationTranslation(Eigen::Quaternion<T>(q[0], q[1], q[2], q[3]),
                                                    Vector3<T>(k[3], k[4], k[5]));
}

// The observable part of the offset's turn, with no parameter that does nothing (which would
// leave LM crawling along a flat valley): none for S (any turn about the centre is a change of
// the angles), k[0] about g1 × g2 for T, k[0]·u + k[1]·v across the axis g for R, with u ⟂ v a
// fixed basis across the starting axis (projected, as g moves a little during the fit).
// The unused parameters are held constant (OffsetManifold).
template <typename T>
Vector3<T> OffsetRotation(JointType type, const T* k, const Vector3<T>& g1, const Vector3<T>& g2,
                          const std::array<Eigen::Vector3d, 2>& across) {
  switch (type) {
    case JointType::kUniversal:
      return g1.cross(g2) * k[0];
    case JointType::kRevolute: {
      const Vector3<T> omega = Cast<T>(across[0]) * k[0] + Cast<T>(across[1]) * k[1];
      return omega - g1 * g1.dot(omega);
    }
    default:
      return Vector3<T>::Zero();
  }
}

// The offset's parameters that OffsetRotation uses: the translation always, 0, 1 or 2 turns.
ceres::Manifold* OffsetManifold(JointType type) {
  switch (type) {
    case JointType::kUniversal:
      return new ceres::SubsetManifold(6, {1, 2});
    case JointType::kRevolute:
      return new ceres::SubsetManifold(6, {2});
    default:
      return new ceres::SubsetManifold(6, {0, 1, 2});
  }
}

// Eigenvalues below this fraction of the largest are numerically null: a symmetric JᵀJ summed over
// thousands of samples carries rounding of about machine epsilon times its largest eigenvalue, so
// 1e-10 leaves six orders of margin while keeping genuinely weak (but present) information.
constexpr double kRankTolerance = 1e-10;

// The subset the projected solver fits first (SolveJoint): large enough that its σ is within
// a few of all samples' even for 3 unknowns a sample, small enough to cost a fraction of a pass.
constexpr std::size_t kSubsetSamples = 200;

// After the step that ends a fit, if it moved no structure parameter by more than
// kPredictedStep (m or rad), the samples' angles are taken from their first-order prediction
// where it moves them by at most kPredictedMove (rad), and solved where it moves them more.
// What the prediction leaves is ~1 % of the move (the Gauss–Newton response leaves out r·∂²r)
// plus a term second order in the step, which a hinge's angle carries alone when its axis
// tilts (the first-order change is zero there): measured at most 4e-6 rad on a 3,000-frame
// dance with artefact, against ~1e-2 rad of noise in one frame's angles; past 5e-4 it reached
// 8e-4 rad, so larger steps solve every sample.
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

// Pseudo-inverse of a symmetric positive semi-definite matrix; `null_count` gets how many
// eigenvalues fell below the rank threshold.
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& a, int* null_count = nullptr) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double top = lambda.size() ? std::max(lambda.maxCoeff(), 0.0) : 0.0;
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(lambda.size());
  int nulls = 0;
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    if (top > 0 && lambda[k] > kRankTolerance * top) {
      inverse[k] = 1.0 / lambda[k];
    } else {
      ++nulls;
    }
  }
  if (null_count) *null_count = nulls;
  return eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
}

// The Gauss–Newton step from the point `blocks` hold, on the blocks' manifolds (a step off
// them, like a quaternion's length, is none LM can take), from the Gauss–Newton information
// the `costs` keep of their last evaluations, stacked: δ = −(R·T)⁺·r̃, T the manifolds' tangent
// bases. Gives the decrease of |r|² it promises (r̃'s share in the range of R·T), NaN when a
// cost did not last evaluate there; with `take`, also moves the blocks by it.
double GaussNewtonStep(const ceres::Problem& problem, const std::vector<double*>& blocks,
                       const std::vector<int>& sizes,
                       const std::vector<internal::ProjectedSamplesCost*>& costs,
                       bool take = false) {
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd root;
  Eigen::VectorXd residual;
  for (const internal::ProjectedSamplesCost* cost : costs) {
    Eigen::MatrixXd own_root;
    Eigen::VectorXd own_residual;
    if (!cost->LastInformationAt(blocks.data(), &own_root, &own_residual)) return kUnknown;
    root.conservativeResize(root.rows() + own_root.rows(), own_root.cols());
    root.bottomRows(own_root.rows()) = own_root;
    residual.conservativeResize(residual.size() + own_residual.size());
    residual.tail(own_residual.size()) = own_residual;
  }
  if (costs.empty()) return kUnknown;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<RowMajor> bases;
  int columns = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (problem.IsParameterBlockConstant(blocks[b])) {
      bases.emplace_back(sizes[b], 0);
    } else if (const ceres::Manifold* manifold = problem.GetManifold(blocks[b])) {
      bases.emplace_back(sizes[b], manifold->TangentSize());
      if (!manifold->PlusJacobian(blocks[b], bases.back().data())) return kUnknown;
    } else {
      bases.push_back(RowMajor::Identity(sizes[b], sizes[b]));
    }
    columns += static_cast<int>(bases.back().cols());
  }
  Eigen::MatrixXd tangent = Eigen::MatrixXd::Zero(root.cols(), columns);
  for (std::size_t b = 0, row = 0, column = 0; b < bases.size(); ++b) {
    tangent.block(row, column, bases[b].rows(), bases[b].cols()) = bases[b];
    row += bases[b].rows();
    column += bases[b].cols();
  }
  const Eigen::MatrixXd a = root * tangent;
  const Eigen::VectorXd gradient = a.transpose() * residual;
  const Eigen::VectorXd step = -PseudoInverse(a.transpose() * a) * gradient;
  const double decrease = -gradient.dot(step);
  if (!take || !step.allFinite()) return decrease;
  for (std::size_t b = 0, column = 0; b < blocks.size(); column += bases[b].cols(), ++b) {
    if (bases[b].cols() == 0) continue;
    const Eigen::VectorXd delta = step.segment(column, bases[b].cols());
    if (const ceres::Manifold* manifold = problem.GetManifold(blocks[b])) {
      std::vector<double> moved(sizes[b]);
      if (!manifold->Plus(blocks[b], delta.data(), moved.data())) return kUnknown;
      std::copy(moved.begin(), moved.end(), blocks[b]);
    } else {
      Eigen::Map<Eigen::VectorXd>(blocks[b], sizes[b]) += delta;
    }
  }
  return decrease;
}

// σ along the largest principal direction of a covariance block, and that direction.
double LargestSigma(const Eigen::MatrixXd& covariance, Eigen::VectorXd* direction = nullptr) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance);
  const Eigen::Index last = covariance.rows() - 1;
  if (direction) *direction = eig.eigenvectors().col(last);
  return std::sqrt(std::max(eig.eigenvalues()[last], 0.0));
}

Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// One fitted sample: its angles and its relative motion as fitted (local coordinates, signed).
struct SampleBlock {
  double* theta;
  DualQuaterniond data;
};

// How a small world-frame displacement of the parent's or child's reference pose changes a
// sample's data: X' = E_p*·X·E_c (a reference pose error right-multiplies every P_s^i). Columns:
// parent rotation about its segment origin (3), parent translation (3), the same for the child;
// rows the 8 coefficients, dual part × `dual_weight`. `p_parent`, `p_child` in local coordinates.
Eigen::Matrix<double, 8, 12> ReferenceSensitivity(const DualQuaterniond& x,
                                                  const Eigen::Vector3d& p_parent,
                                                  const Eigen::Vector3d& p_child,
                                                  double dual_weight) {
  Eigen::Matrix<double, 8, 12> g;
  for (int k = 0; k < 6; ++k) {
    // A small rotation ω about p is 1 + ½(0, ω) + ε·½(0, p × ω); a translation t is 1 + ε·½(0, t).
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k % 3);
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d& p = side == 0 ? p_parent : p_child;
      const Eigen::Vector3d real = k < 3 ? Eigen::Vector3d(0.5 * e) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d dual =
          k < 3 ? Eigen::Vector3d(0.5 * p.cross(e)) : Eigen::Vector3d(0.5 * e);
      const DualQuaterniond xi(Eigen::Quaterniond(0, real.x(), real.y(), real.z()),
                               Eigen::Quaterniond(0, dual.x(), dual.y(), dual.z()));
      // E* = 1 − ξ to first order for the parent; E = 1 + ξ for the child.
      const Eigen::Matrix<double, 8, 1> column =
          side == 0 ? Eigen::Matrix<double, 8, 1>(-(xi * x).vector8())
                    : Eigen::Matrix<double, 8, 1>((x * xi).vector8());
      g.col(side * 6 + k) = column;
    }
  }
  g.bottomRows<4>() *= dual_weight;
  return g;
}

// How a tangent step moves the structure's ambient parameters (those of StructureJacobian).
struct StructureBlocks {
  Eigen::MatrixXd tangent;  ///< ambient × tangent: d(ambient)/d(step) at the solution
  int nuisance = 0;         ///< trailing tangent parameters to eliminate (the child's offset)
};

// The covariance of the structure's tangent step with the angles eliminated (JointUncertainty).
// `at_solution`: the structure both solvers' residuals run on, prepared at the solution (its
// derivative columns are the ambient parameters in StructureBlocks order). `all_squares`: Σ|r|²
// over every sample at the solution, or negative if not known.
JointUncertainty MeasureUncertainty(JointType type, const StructureBlocks& structure,
                                    const std::vector<SampleBlock>& samples,
                                    const internal::PreparedJoint& at_solution,
                                    const ceres::LossFunction* loss,
                                    const std::array<Eigen::Vector3d, 2>& axes_world,
                                    const Eigen::Vector3d& p_parent, const Eigen::Vector3d& p_child,
                                    double dual_weight, double all_squares) {
  JointUncertainty out;
  const int dof = DegreesOfFreedom(type);
  const int ambient = static_cast<int>(structure.tangent.rows());
  const int p = static_cast<int>(structure.tangent.cols());
  const std::size_t n = samples.size();
  const double redundancy = 8.0 * n - p - static_cast<double>(n) * dof;
  if (redundancy <= 0) return out;

  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(p, p);
  double weighted_squares = 0.0;
  // For the reference poses' error: the structure's sensitivity to it, and the moments that
  // estimate the segment poses' per-frame noise (rotation σ_ω², translation σ_t²) from the real
  // and dual residuals: E|r_part|² = σ_ω²·a_part + σ_t²·b_part.
  Eigen::MatrixXd reference = Eigen::MatrixXd::Zero(p, 12);
  Eigen::Matrix2d moments = Eigen::Matrix2d::Zero();
  Eigen::Vector2d observed = Eigen::Vector2d::Zero();
  // Every term below is a sum over samples whose σ's need two digits, not sixteen: past
  // kUncertaintySamples an even subset stands for all of them, each term scaled by n / used.
  // The information terms vary smoothly along a capture, so an even subset sums them like a
  // quadrature, far better than 1 %. The residual variance is all samples' own (`all_squares`,
  // Σ|r|² at the solution) when the solver knows it, as it does without a robust loss; else,
  // and for the split of the reference poses' noise below, 100 samples' 4 coefficients a part
  // give √(2/400) ≈ 7 % on a variance, 3.5 % on a σ.
  constexpr std::size_t kUncertaintySamples = 100;
  const std::size_t stride = std::max<std::size_t>(1, n / kUncertaintySamples);
  const double scale = static_cast<double>(n) / static_cast<double>((n + stride - 1) / stride);
  // Fixed sizes padded with zeros (T's 12 tangent parameters, 3 angles are the most), so the
  // per-sample products are vectorised; zero columns stay zero throughout.
  using Padded = Eigen::Matrix<double, 8, 12>;
  // The tangent map is mostly identity (a manifold's block aside), so J_s = J_ambient·T goes by
  // its nonzero entries.
  struct Entry {
    int ambient, tangent;
    double value;
  };
  std::vector<Entry> tangent;
  for (int c = 0; c < p; ++c) {
    for (int k = 0; k < ambient; ++k) {
      if (structure.tangent(k, c) != 0) tangent.push_back({k, c, structure.tangent(k, c)});
    }
  }
  Eigen::Matrix<double, 8, 3> a = Eigen::Matrix<double, 8, 3>::Zero();
  Eigen::Matrix<double, 12, 12> h_sum = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 12> reference_sum = Eigen::Matrix<double, 12, 12>::Zero();
  for (std::size_t index = 0; index < n; index += stride) {
    const SampleBlock& sample = samples[index];
    internal::ResidualVector r;
    internal::AngleJacobian j_a;
    internal::StructureJacobian j_ambient;
    internal::EvaluateJointResidual(at_solution, sample.data.vector8(), sample.theta, &r, &j_a,
                                    &j_ambient);
    a.leftCols(dof) = j_a.leftCols(dof);
    Padded j_s = Padded::Zero();
    for (const Entry& e : tangent) j_s.col(e.tangent) += e.value * j_ambient.col(e.ambient);
    // Q = I − Jₐ(JₐᵀJₐ)⁻¹Jₐᵀ projects out what this sample's own angles absorb: JₛᵀQJₛ is its
    // Schur complement term JₛᵀJₛ − JₛᵀJₐ(JₐᵀJₐ)⁻¹JₐᵀJₛ. (JₐᵀJₐ is never singular: the
    // hinges' derivatives are independent whatever the motion; its padding is the identity.)
    Eigen::Matrix3d normal = a.transpose().lazyProduct(a);
    for (int k = dof; k < 3; ++k) normal(k, k) = 1.0;
    const Eigen::Matrix3d normal_inverse = normal.inverse();
    auto project = [&](const auto& m) {
      using Columns = std::decay_t<decltype(m)>;
      return Columns(m - a.lazyProduct(normal_inverse.lazyProduct(a.transpose().lazyProduct(m))));
    };
    // The residual at the sample's optimal angles, to first order: Q·r. The angles may be a
    // first-order prediction (kPredictedMove), ~1e-6 rad off; an S joint's angles absorb nearly
    // all rotation, so its real part's |r|², which the rotation noise is estimated from, is
    // small enough (~1e-10 a sample) that such an error would move that estimate by ~1 %.
    r = project(r);
    // A robust loss weighs each sample by ρ'(s) (the Gauss–Newton approximation Ceres uses).
    double weight = scale;
    const double squares = r.squaredNorm();
    if (loss) {
      double rho[3];
      loss->Evaluate(squares, rho);
      weight = scale * rho[1];
    }
    weighted_squares += weight * squares;
    // JₛᵀQJₛ = (QJₛ)ᵀ(QJₛ), Q being a projector: its lower triangle over the p columns used.
    const Padded q_js = project(j_s);
    for (int c = 0; c < p; ++c) {
      for (int d = c; d < p; ++d) h_sum(d, c) += weight * q_js.col(d).dot(q_js.col(c));
    }
    const Eigen::Matrix<double, 8, 12> qg =
        project(ReferenceSensitivity(sample.data, p_parent, p_child, dual_weight));
    for (int c = 0; c < p; ++c) {
      reference_sum.row(c) += weight * q_js.col(c).transpose().lazyProduct(qg);
    }
    for (int part = 0; part < 2; ++part) {
      const Eigen::Matrix<double, 4, 12> rows = qg.middleRows<4>(4 * part);
      moments(part, 0) +=
          weight * (rows.middleCols<3>(0).squaredNorm() + rows.middleCols<3>(6).squaredNorm());
      moments(part, 1) +=
          weight * (rows.middleCols<3>(3).squaredNorm() + rows.middleCols<3>(9).squaredNorm());
      observed[part] += weight * r.segment<4>(4 * part).squaredNorm();
    }
  }
  h = h_sum.topLeftCorner(p, p).selfadjointView<Eigen::Lower>();
  reference = reference_sum.topRows(p);
  const double variance = (all_squares >= 0 ? all_squares : weighted_squares) / redundancy;
  if (structure.nuisance > 0) {
    // Marginalise the offset: H ← A − B·C⁺·Bᵀ and the reference term likewise, so what the
    // offset absorbs (the child's reference noise) stays out of the structure's σ, and the
    // offset's own gauge directions are never counted as undetermined structure.
    const int m = p - structure.nuisance, k = structure.nuisance;
    const Eigen::MatrixXd c_inverse = PseudoInverse(h.bottomRightCorner(k, k));
    const Eigen::MatrixXd b = h.topRightCorner(m, k);
    const Eigen::MatrixXd reduced = h.topLeftCorner(m, m) - b * c_inverse * b.transpose();
    const Eigen::MatrixXd reduced_reference =
        reference.topRows(m) - b * c_inverse * reference.bottomRows(k);
    h = reduced;
    reference = reduced_reference;
  }
  const Eigen::MatrixXd h_inverse = PseudoInverse(h, &out.undetermined_directions);
  // Per-frame noise, white over the samples, averages down as σ²·H⁺ ...
  Eigen::MatrixXd covariance = variance * h_inverse;
  // ... but the reference frame's noise is in every sample alike and does not. With the segment
  // poses' per-frame noise (σ_ω², σ_t²) estimated from the residuals (corrected for the
  // structure's share of the parameters), the same noise on both reference poses moves the
  // structure by H⁺·Σᵢ JₛᵀQᵢGᵢ·e.
  observed *= (8.0 * n - static_cast<double>(n) * dof) / redundancy;
  Eigen::Vector2d noise = Eigen::Vector2d::Constant(-1.0);
  if (std::abs(moments.determinant()) > kRankTolerance * moments.squaredNorm()) {
    noise = moments.inverse() * observed;
  }
  if (!(noise[0] >= 0 && noise[1] >= 0)) {
    // The residuals do not support both: explain them with the one that fits them better.
    const double total = observed.sum();
    const Eigen::Vector2d rotation_only(total / std::max(moments.col(0).sum(), 1e-300), 0.0);
    const Eigen::Vector2d translation_only(0.0, total / std::max(moments.col(1).sum(), 1e-300));
    noise = (moments * rotation_only - observed).squaredNorm() <=
                    (moments * translation_only - observed).squaredNorm()
                ? rotation_only
                : translation_only;
  }
  Eigen::Matrix<double, 12, 1> pose_variance;
  for (int k = 0; k < 12; ++k) pose_variance[k] = noise[(k % 6) < 3 ? 0 : 1];
  const Eigen::MatrixXd sensitivity = h_inverse * reference;
  covariance += sensitivity * pose_variance.asDiagonal() * sensitivity.transpose();

  switch (type) {
    case JointType::kSpherical:
    case JointType::kUniversal: {
      Eigen::VectorXd direction;
      out.centre_m = LargestSigma(covariance.topLeftCorner(3, 3), &direction);
      out.centre_direction = direction.head<3>();
      if (type == JointType::kUniversal) {
        // The step's last three are the world rotation vector ω that turns both axes: g ← g + ω×g.
        const Eigen::Matrix3d omega = covariance.block(3, 3, 3, 3);
        for (const Eigen::Vector3d& g : axes_world) {
          out.axes_rad.push_back(LargestSigma(Cross(g) * omega * Cross(g).transpose()));
        }
      }
      break;
    }
    case JointType::kRevolute:
      out.line_m = LargestSigma(covariance.topLeftCorner(2, 2));
      out.axes_rad.push_back(LargestSigma(covariance.bottomRightCorner(2, 2)));
      break;
    case JointType::kRigid:
      break;
  }
  return out;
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
  const int dof = DegreesOfFreedom(type);
  const std::size_t n = motion.relative.size();

  if (dof > 0 && n > 0) {
    // Work about a point at the joint: X' = T(−o)·X·T(o), centre c' = c − o.
    const Eigen::Vector3d o =
        options.local_origin ? Eigen::Vector3d(0.5 * (motion.parent_origin + motion.child_origin))
                             : Eigen::Vector3d::Zero();
    const DualQuaterniond to_local = DualQuaterniond::FromTranslation(-o);
    const DualQuaterniond from_local = DualQuaterniond::FromTranslation(o);
    const double dual_weight =
        options.translation_scale_m > 0 ? 1.0 / options.translation_scale_m : 1.0;

    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options);

    Eigen::Vector3d centre = initial.joint.center - o;
    double rotation[4] = {1, 0, 0, 0};
    double line[6] = {centre.x(), centre.y(), centre.z(), 0, 0, 0};
    if (type == JointType::kRevolute) {
      for (int k = 0; k < 3; ++k) line[3 + k] = initial.joint.axes[0][k];
    }
    // K: the child's offset in local coordinates (rotation vector, translation), held at zero
    // when the options ask for the paper's model X = J(θ).
    double offset[6] = {0, 0, 0, 0, 0, 0};
    std::array<Eigen::Vector3d, 2> across;
    if (type == JointType::kRevolute) {
      across[0] = initial.joint.axes[0].unitOrthogonal();
      across[1] = initial.joint.axes[0].cross(across[0]);
    }
    Joint local = initial.joint;  // the starting model, about the local origin
    local.center -= o;
    const bool projected = options.solver == JointSolver::kProjected;
    internal::ProjectedSamples projection;
    projection.fixed.type = type;
    projection.fixed.dual_weight = dual_weight;
    projection.fixed.across = across;
    for (std::size_t k = 0; k < initial.joint.axes.size() && k < 3; ++k) {
      projection.fixed.axes[k] = initial.joint.axes[k];
    }
    projection.angles = out.angles.data();
    // The structure's parameter blocks (the offset with all six parameters).
    std::vector<double*> structure_blocks;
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
    // Every sample's cost of --solver blocks, and the uncertainty at the solution, share the
    // structure's preparation.
    const auto shared_structure = std::make_shared<internal::SharedStructure>(projection.fixed);
    std::vector<SampleBlock> samples;
    samples.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      // T(−o)·X·T(o) = (q, d + (0, q_v × o)), without the two products.
      const DualQuaterniond& captured = motion.relative[i];
      const Eigen::Vector3d shift = captured.real().vec().cross(o);
      DualQuaterniond x(
          captured.real(),
          Eigen::Quaterniond(captured.dual().w(), captured.dual().x() + shift.x(),
                             captured.dual().y() + shift.y(), captured.dual().z() + shift.z()));
      // J(θ + 2π) = −J(θ): match the data's sign to the starting model so that each frame's
      // angles stay on the branch they start on.
      const DualQuaterniond start_model = local.Displacement(&out.angles[i * dof]);
      if (start_model.vector8().dot(x.vector8()) < 0) x = -x;
      double* theta = &out.angles[i * dof];
      // With the offset model the reference sample, X = I by definition, is the one sample
      // without the reference frame's error, so it would pull the fit; its angles follow below.
      if (options.child_offset && motion.frames[i] == motion.reference_frame) continue;
      samples.push_back({theta, x});
      if (projected) {
        projection.data.push_back(x.vector8());
        projection.angle_offset.push_back(i * dof);
        continue;
      }
      std::vector<double*> blocks = structure_blocks;
      blocks.push_back(theta);
      problem.AddResidualBlock(new internal::SampleBlockCost(shared_structure, x.vector8()),
                               loss.get(), blocks);
    }
    // The projected problem's blocks, in internal::StructureBlockSizes order: the offset holds
    // only the parameters it uses, so it needs no manifold (whose Jacobian Ceres would multiply
    // into every block's).
    double used_offset[6] = {0, 0, 0, 0, 0, 0};
    std::vector<double*> projected_blocks = structure_blocks;
    if (!projected_blocks.empty()) projected_blocks.back() = used_offset;
    std::vector<internal::ProjectedSamplesCost*> projected_costs;  // (owned by `problem`)
    // Without a loss, samples share a cost function that hands Ceres their combined Gauss–Newton
    // information (ProjectedSamplesCost, compressed), and it keeps that information of the point
    // Ceres stands on, so the step from there is known without a pass.
    const bool compressed = projected && !loss;
    // With enough samples, every k-th (200 to 400 of them) is fitted first (below), and the fit
    // of all has two costs, that subset and the rest, so the subset's last evaluation, where the
    // fit of all starts, is not made again.
    internal::ProjectedSamples subset, rest;
    internal::ProjectedSamplesCost* subset_cost = nullptr;
    if (compressed && projection.data.size() >= 2 * kSubsetSamples) {
      const std::size_t stride = projection.data.size() / kSubsetSamples;
      for (internal::ProjectedSamples* part : {&subset, &rest}) {
        part->fixed = projection.fixed;
        part->angles = projection.angles;
      }
      for (std::size_t i = 0; i < projection.data.size(); ++i) {
        internal::ProjectedSamples& part = i % stride == 0 ? subset : rest;
        part.data.push_back(projection.data[i]);
        part.angle_offset.push_back(projection.angle_offset[i]);
      }
      for (internal::ProjectedSamples* part : {&subset, &rest}) {
        projected_costs.push_back(
            new internal::ProjectedSamplesCost(part, 0, part->data.size(), true));
        problem.AddResidualBlock(projected_costs.back(), nullptr, projected_blocks);
      }
      subset_cost = projected_costs.front();
    } else if (projected) {
      // A robust loss must see each sample's residual alone, so it gets a block per sample.
      const std::size_t count = projection.data.size();
      const std::size_t run = loss ? 1 : std::max<std::size_t>(count, 1);
      for (std::size_t begin = 0; begin < count; begin += run) {
        projected_costs.push_back(new internal::ProjectedSamplesCost(
            &projection, begin, std::min(count, begin + run), !loss));
        problem.AddResidualBlock(projected_costs.back(), loss.get(), projected_blocks);
      }
    }
    // Unit axes on their manifolds; the paper's model holds the offset at zero.
    const auto constrain = [&](ceres::Problem& p) {
      if (type == JointType::kUniversal) p.SetManifold(rotation, new ceres::QuaternionManifold);
      if (type == JointType::kRevolute) p.SetManifold(line, new ceres::LineManifold<3>);
      if (!options.child_offset) {
        p.SetParameterBlockConstant(projected ? used_offset : offset);
      } else if (!projected) {
        p.SetManifold(offset, OffsetManifold(type));
      }
    };
    constrain(problem);

    ceres::Solver::Options solver;
    // The blocks' angles are eliminated frame by frame by the Schur complement; the projected
    // problem has the structure alone, a handful of parameters.
    solver.linear_solver_type = projected ? ceres::DENSE_NORMAL_CHOLESKY : ceres::DENSE_SCHUR;
    solver.max_num_iterations = options.max_iterations;
    solver.function_tolerance = 1e-9;
    solver.gradient_tolerance = 1e-14;
    solver.parameter_tolerance = 1e-9;
    solver.num_threads = 1;
    // HUMSYNTH_LM_TRACE=1 in the environment prints Ceres' per-iteration table (for diagnosis).
    solver.logging_type =
        std::getenv("HUMSYNTH_LM_TRACE") ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
    solver.minimizer_progress_to_stdout = std::getenv("HUMSYNTH_LM_TRACE") != nullptr;
    // ν: residuals less the angles and the structure's free tangent parameters (the problem's
    // own count: a constant block has none, a manifold its tangent size).
    // (A robust loss's cost is no residual variance: bad frames would make σ look large and
    // end the fit early, so it is left to Ceres' tolerances.)
    double structure_parameters = 0;
    for (const double* block : projected ? projected_blocks : structure_blocks) {
      if (!problem.HasParameterBlock(block) || problem.IsParameterBlockConstant(block)) continue;
      structure_parameters += problem.ParameterBlockTangentSize(block);
    }
    const auto redundancy = [&](std::size_t count) {
      return loss ? 0.0 : 8.0 * count - static_cast<double>(count) * dof - structure_parameters;
    };
    const std::vector<int> block_sizes = internal::StructureBlockSizes(type);
    // (The compressed costs' information is of the parameter blocks, so they are kept current.)
    solver.update_state_every_iteration = compressed;
    const auto newton_step = [&](const ceres::Problem& p,
                                 std::vector<internal::ProjectedSamplesCost*> costs) {
      return [&p, &projected_blocks, &block_sizes, costs] {
        return GaussNewtonStep(p, projected_blocks, block_sizes, costs);
      };
    };
    ceres::Solver::Summary summary;
    int iterations = 0;
    double rate = std::numeric_limits<double>::quiet_NaN();
    if (subset_cost) {
      // Most of the way on the subset alone: its optimum is a few of the structure's σ from the
      // optimum of all, close enough that one Gauss–Newton step over all samples, at the rate
      // of convergence the subset's own steps measure, lands within 0.1σ (ConvergenceCallback).
      // So every sample is solved once, with derivatives, instead of three or four times.
      // (The cost is `problem`'s; this problem only borrows it.)
      ceres::Problem::Options borrowing = problem_options;
      borrowing.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      ceres::Problem first(borrowing);
      first.AddResidualBlock(subset_cost, nullptr, projected_blocks);
      constrain(first);
      ceres::Solver::Options on_subset = solver;
      // The fit of all then starts (δ/σ)² ≈ p·(n/m − 1) from its optimum (m of n samples, p
      // parameters: the subset's estimate scatters about the one of all by σ²·(n/m − 1) in each),
      // and can end in one step only if the rate handed over is known to be small enough for
      // that step, so the subset goes on until it is. (A rate measured far from the optimum
      // carries the quadratic term too; nearer, it drops, seen 0.047 → 0.001.)
      const double next_step =
          structure_parameters *
          (static_cast<double>(samples.size()) / static_cast<double>(subset.data.size()) - 1);
      ConvergenceCallback subset_converged(8 * subset.data.size(), redundancy(subset.data.size()),
                                           newton_step(first, {subset_cost}),
                                           std::numeric_limits<double>::quiet_NaN(),
                                           /*may_take_step=*/true, next_step);
      on_subset.callbacks = {&subset_converged};
      ceres::Solve(on_subset, &first, &summary);
      iterations += static_cast<int>(summary.iterations.size()) - 1;
      rate = subset_converged.rate();
    }
    ConvergenceCallback converged(
        8 * n, redundancy(samples.size()),
        compressed ? newton_step(problem, projected_costs) : std::function<double()>(), rate);
    solver.callbacks.push_back(&converged);
    ceres::Solve(solver, &problem, &summary);

    out.report.converged = summary.termination_type == ceres::CONVERGENCE ||
                           summary.termination_type == ceres::USER_SUCCESS;
    out.report.iterations = iterations + static_cast<int>(summary.iterations.size()) - 1;
    out.report.initial_cost = summary.initial_cost;
    out.report.final_cost = summary.final_cost;
    out.report.message = summary.message;
    internal::JointParameters at_solution = projection.fixed;
    if (projected) {
      // Ceres' last evaluation may have been a step it rejected, or the structure takes a step
      // of its own below: bring every sample's angles to where the blocks are, and sum |r|².
      const auto solve_angles = [&](double* squares) {
        *squares = 0.0;
        for (const internal::ProjectedSamplesCost* cost : projected_costs) {
          double own = 0.0;
          if (!cost->SolveAnglesAt(projected_blocks.data(), &own)) return false;
          *squares += own;
        }
        return true;
      };
      double squares = 0.0;
      bool solved = false;
      if (converged.take_step()) {
        const std::vector<double> before = internal::Flatten(projected_blocks.data(), block_sizes);
        // The subset's Gauss–Newton information where the step starts, if it is there.
        Eigen::MatrixXd subset_root;
        Eigen::VectorXd subset_residual;
        const bool subset_known =
            subset_cost &&
            subset_cost->LastInformationAt(projected_blocks.data(), &subset_root, &subset_residual);
        const double promised =
            GaussNewtonStep(problem, projected_blocks, block_sizes, projected_costs, /*take=*/true);
        // The check Ceres would have made: the step must bring at least half the decrease
        // Gauss–Newton promised, that is, the quadratic model may be off by at most half of
        // it. If not (the rate misjudged), LM goes on from the better point, taking no
        // unchecked step.
        bool accepted = false;
        // How far the step moved the structure, parameter by parameter (m or rad).
        const std::vector<double> after = internal::Flatten(projected_blocks.data(), block_sizes);
        const Eigen::VectorXd change =
            Eigen::Map<const Eigen::VectorXd>(after.data(), after.size()) -
            Eigen::Map<const Eigen::VectorXd>(before.data(), before.size());
        const bool predict =
            subset_known && promised >= 0 && change.lpNorm<Eigen::Infinity>() <= kPredictedStep;
        if (predict) {
          // Checked on the subset (200–400 samples, not all): every sample's angles move to their
          // first-order prediction, the subset's are solved afresh, and their |r|² must be what
          // the subset's own model at the start predicts, to within the subset's share of that
          // half.
          const double predicted = (subset_residual + subset_root * change).squaredNorm();
          double actual = 0.0;
          solved = true;
          for (const internal::ProjectedSamplesCost* cost : projected_costs) {
            const double solve_past = cost == subset_cost ? kNever : kPredictedMove;
            solved = solved && cost->PredictAnglesAt(projected_blocks.data(), solve_past) >= 0;
          }
          solved = solved && subset_cost->SolveAnglesAt(projected_blocks.data(), &actual);
          const double share = static_cast<double>(subset.data.size()) / samples.size();
          accepted = solved && std::abs(actual - predicted) <= 0.5 * promised * share;
          squares = 2 * summary.final_cost - promised;
        } else {
          // A larger step, or no subset: the final angles' pass over all samples is the check.
          solved = promised >= 0 && solve_angles(&squares);
          accepted = solved && 2 * summary.final_cost - squares >= 0.5 * promised;
        }
        if (accepted) {
          ++out.report.iterations;
          out.report.message += "; ended by one Gauss–Newton step within 0.1σ of the optimum";
          if (solver.minimizer_progress_to_stdout) {
            std::printf("%s\n", out.report.message.c_str());
          }
        } else {
          // Back to where the step started unless the step is known to have lowered the cost
          // (the subset's check cannot say: the step is meant to raise the subset's own).
          if (predict || !solved || squares > 2 * summary.final_cost) {
            internal::Unflatten(before, block_sizes, projected_blocks.data());
          }
          ConvergenceCallback checked(8 * n, redundancy(samples.size()),
                                      newton_step(problem, projected_costs), rate,
                                      /*may_take_step=*/false);
          solver.callbacks = {&checked};
          ceres::Solve(solver, &problem, &summary);
          out.report.converged = summary.termination_type == ceres::CONVERGENCE ||
                                 summary.termination_type == ceres::USER_SUCCESS;
          out.report.iterations += static_cast<int>(summary.iterations.size()) - 1;
          out.report.message = summary.message;
          solved = false;
        }
      }
      if (!solved && !solve_angles(&squares)) {
        out.report.converged = false;
        out.report.message += "; a frame's angles could not be solved at the final structure";
      }
      if (!loss) out.report.final_cost = 0.5 * squares;
      internal::BindParameters(projected_blocks.data(), &at_solution);
      std::copy(at_solution.offset, at_solution.offset + 6, offset);
    }

    switch (type) {
      case JointType::kSpherical:
        out.joint.center = centre + o;
        break;
      case JointType::kUniversal: {
        out.joint.center = centre + o;
        for (int k = 0; k < 2; ++k) {
          Eigen::Vector3d g;
          ceres::UnitQuaternionRotatePoint(rotation, initial.joint.axes[k].data(), g.data());
          out.joint.axes[k] = g.normalized();
        }
        // Keep them exactly perpendicular after the rounding of the rotation.
        out.joint.axes[1] =
            (out.joint.axes[1] - out.joint.axes[1].dot(out.joint.axes[0]) * out.joint.axes[0])
                .normalized();
        break;
      }
      case JointType::kRevolute: {
        const Eigen::Vector3d point(line[0], line[1], line[2]);
        const Eigen::Vector3d direction = Eigen::Vector3d(line[3], line[4], line[5]).normalized();
        // Report the point of the axis nearest the segments' midpoint: where along a hinge axis
        // the centre lies is never determined by the motion.
        const Eigen::Vector3d midpoint = 0.5 * (motion.parent_origin + motion.child_origin) - o;
        out.joint.center = point + direction * direction.dot(midpoint - point) + o;
        out.joint.axes[0] = direction;
        break;
      }
      case JointType::kRigid:
        break;
    }

    {
      Eigen::Vector3d g1 = Eigen::Vector3d::Zero(), g2 = Eigen::Vector3d::Zero();
      // (The reference sample's angles are set below, once K is known.)
      if (type == JointType::kUniversal) {
        g1 = out.joint.axes[0];
        g2 = out.joint.axes[1];
      } else if (type == JointType::kRevolute) {
        g1 = g2 = out.joint.axes[0];
      }
      const DualQuaterniond offset_local =
          Offset(OffsetRotation(type, offset, g1, g2, across), offset);
      out.child_offset = from_local * offset_local * to_local;
    }
    for (std::size_t i = 0; options.child_offset && i < n; ++i) {
      if (motion.frames[i] != motion.reference_frame) continue;
      JointIkOptions ik;
      ik.dual_weight = dual_weight;
      ik.offset = out.child_offset;
      SolveJointAngles(out.joint, motion.relative[i], i ? &out.angles[(i - 1) * dof] : nullptr,
                       &out.angles[i * dof], ik, o);
    }

    StructureBlocks structure;
    switch (type) {
      case JointType::kSpherical:
        structure.tangent = Eigen::Matrix3d::Identity();
        break;
      case JointType::kUniversal: {
        // q ← exp(ω/2)·q for a world rotation vector ω: dq/dω = ½·(−q_vᵀ; q_w·I − [q_v]×).
        structure.tangent = Eigen::MatrixXd::Zero(7, 6);
        structure.tangent.topLeftCorner(3, 3).setIdentity();
        const Eigen::Vector3d q_v(rotation[1], rotation[2], rotation[3]);
        structure.tangent.block(3, 3, 1, 3) = -0.5 * q_v.transpose();
        structure.tangent.block(4, 3, 3, 3) =
            0.5 * (rotation[0] * Eigen::Matrix3d::Identity() - Cross(q_v));
        break;
      }
      case JointType::kRevolute: {
        // Steps across the line only: the point moves and the direction turns in the plane
        // perpendicular to it (the slide along the axis, a pure gauge, is no parameter).
        const Eigen::Vector3d d = Eigen::Vector3d(line[3], line[4], line[5]).normalized();
        const Eigen::Vector3d a = d.unitOrthogonal(), b = d.cross(a);
        structure.tangent = Eigen::MatrixXd::Zero(6, 4);
        structure.tangent.block(0, 0, 3, 1) = a;
        structure.tangent.block(0, 1, 3, 1) = b;
        structure.tangent.block(3, 2, 3, 1) = a;
        structure.tangent.block(3, 3, 3, 1) = b;
        break;
      }
      case JointType::kRigid:
        break;
    }
    // The offset's ambient parameters are its tangent ones; MeasureUncertainty eliminates them.
    const Eigen::MatrixXd own = structure.tangent;
    structure.tangent = Eigen::MatrixXd::Zero(own.rows() + 6, own.cols() + 6);
    structure.tangent.topLeftCorner(own.rows(), own.cols()) = own;
    structure.tangent.bottomRightCorner(6, 6).setIdentity();
    structure.nuisance = options.child_offset ? 6 : 0;
    if (!options.child_offset) {
      // A constant block carries no information: drop its columns from the tangent.
      structure.tangent.conservativeResize(Eigen::NoChange, own.cols());
    }
    std::array<Eigen::Vector3d, 2> axes_world = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    for (std::size_t k = 0; k < 2 && k < out.joint.axes.size(); ++k) {
      axes_world[k] = out.joint.axes[k];
    }
    // Both solvers' residual at the solution (the offset block holds the solution for both).
    const internal::PreparedJoint solution = shared_structure->At(structure_blocks.data());
    out.uncertainty = MeasureUncertainty(type, structure, samples, solution, loss.get(), axes_world,
                                         motion.parent_origin - o, motion.child_origin - o,
                                         dual_weight, loss ? -1.0 : 2 * out.report.final_cost);
  }

  out.errors = MeasureJointErrors(out.joint, out.angles, motion.relative, motion.child_origin,
                                  out.child_offset);
  out.ranges = ObservedRanges(out.joint, out.angles);
  out.report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace humsynth::synth
