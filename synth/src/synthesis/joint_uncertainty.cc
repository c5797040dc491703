#include "synthesis/internal/joint_uncertainty.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "synthesis/internal/pseudo_inverse.h"

namespace humsynth::synth::internal {
namespace {

// Every term below is a sum over samples whose σ's need two digits, not sixteen: past
// kUncertaintySamples an even subset stands for all of them, each term scaled by n / used.
// The information terms vary smoothly along a capture, so an even subset sums them like a
// quadrature, far better than 1 %. The residual variance is all samples' own (`all_squares`,
// Σ|r|² at the solution) when the solver knows it, as it does without a robust loss; else,
// and for the split of the reference poses' noise below, 100 samples' 4 coefficients a part
// give √(2/400) ≈ 7 % on a variance, 3.5 % on a σ.
constexpr std::size_t kUncertaintySamples = 100;

// Fixed sizes padded with zeros (T's 12 tangent parameters, 3 angles are the most), so the
// per-sample products are vectorised; zero columns stay zero throughout.
using Padded = Eigen::Matrix<double, 8, 12>;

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

// A nonzero entry of the tangent map. The map is mostly identity (a manifold's block aside), so
// J_s = J_ambient·T goes by its nonzero entries.
struct TangentEntry {
  int ambient, tangent;
  double value;
};

std::vector<TangentEntry> NonzeroEntries(const Eigen::MatrixXd& tangent) {
  std::vector<TangentEntry> entries;
  for (int c = 0; c < tangent.cols(); ++c) {
    for (int k = 0; k < tangent.rows(); ++k) {
      if (tangent(k, c) != 0) entries.push_back({k, c, tangent(k, c)});
    }
  }
  return entries;
}

// What a sample's terms are taken with: the structure at the solution and how its tangent step
// moves it, the loss, and where the reference poses' segment origins are (local coordinates).
struct SampleModel {
  const PreparedJoint& at_solution;
  std::vector<TangentEntry> tangent;
  int dof;
  int p;  // tangent parameters
  const ceres::LossFunction* loss;
  const Eigen::Vector3d& p_parent;
  const Eigen::Vector3d& p_child;
  double dual_weight;
};

// The sums over samples, each sample weighted and scaled to stand for the samples it represents.
// For the reference poses' error: the structure's sensitivity to it, and the moments that
// estimate the segment poses' per-frame noise (rotation σ_ω², translation σ_t²) from the real
// and dual residuals: E|r_part|² = σ_ω²·a_part + σ_t²·b_part.
struct SampleSums {
  Eigen::Matrix<double, 12, 12> h = Eigen::Matrix<double, 12, 12>::Zero();  // lower triangle
  Eigen::Matrix<double, 12, 12> reference = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix2d moments = Eigen::Matrix2d::Zero();
  Eigen::Vector2d observed = Eigen::Vector2d::Zero();
  double weighted_squares = 0.0;
};

// Adds one sample's terms, with `scale` the samples it stands for.
void AddSample(const SampleBlock& sample, const SampleModel& model, double scale,
               SampleSums* sums) {
  const int dof = model.dof, p = model.p;
  ResidualVector r;
  AngleJacobian j_a;
  StructureJacobian j_ambient;
  EvaluateJointResidual(model.at_solution, sample.data.vector8(), sample.theta, &r, &j_a,
                        &j_ambient);
  Eigen::Matrix<double, 8, 3> a = Eigen::Matrix<double, 8, 3>::Zero();
  a.leftCols(dof) = j_a.leftCols(dof);
  Padded j_s = Padded::Zero();
  for (const TangentEntry& e : model.tangent) {
    j_s.col(e.tangent) += e.value * j_ambient.col(e.ambient);
  }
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
  // first-order prediction (ProjectedSamplesCost::PredictAnglesAt), ~1e-6 rad off; an S joint's
  // angles absorb nearly all rotation, so its real part's |r|², which the rotation noise is
  // estimated from, is small enough (~1e-10 a sample) that such an error would move that estimate
  // by ~1 %.
  r = project(r);
  // A robust loss weighs each sample by ρ'(s) (the Gauss–Newton approximation Ceres uses).
  double weight = scale;
  const double squares = r.squaredNorm();
  if (model.loss) {
    double rho[3];
    model.loss->Evaluate(squares, rho);
    weight = scale * rho[1];
  }
  sums->weighted_squares += weight * squares;
  // JₛᵀQJₛ = (QJₛ)ᵀ(QJₛ), Q being a projector: its lower triangle over the p columns used.
  const Padded q_js = project(j_s);
  for (int c = 0; c < p; ++c) {
    for (int d = c; d < p; ++d) sums->h(d, c) += weight * q_js.col(d).dot(q_js.col(c));
  }
  const Eigen::Matrix<double, 8, 12> qg =
      project(ReferenceSensitivity(sample.data, model.p_parent, model.p_child, model.dual_weight));
  for (int c = 0; c < p; ++c) {
    sums->reference.row(c) += weight * q_js.col(c).transpose().lazyProduct(qg);
  }
  for (int part = 0; part < 2; ++part) {
    const Eigen::Matrix<double, 4, 12> rows = qg.middleRows<4>(4 * part);
    sums->moments(part, 0) +=
        weight * (rows.middleCols<3>(0).squaredNorm() + rows.middleCols<3>(6).squaredNorm());
    sums->moments(part, 1) +=
        weight * (rows.middleCols<3>(3).squaredNorm() + rows.middleCols<3>(9).squaredNorm());
    sums->observed[part] += weight * r.segment<4>(4 * part).squaredNorm();
  }
}

// The sums over an even subset of at most about kUncertaintySamples samples, scaled to all.
SampleSums SumSamples(const std::vector<SampleBlock>& samples, const SampleModel& model) {
  const std::size_t n = samples.size();
  const std::size_t stride = std::max<std::size_t>(1, n / kUncertaintySamples);
  const double scale = static_cast<double>(n) / static_cast<double>((n + stride - 1) / stride);
  SampleSums sums;
  for (std::size_t index = 0; index < n; index += stride) {
    AddSample(samples[index], model, scale, &sums);
  }
  return sums;
}

// Marginalises the offset: H ← A − B·C⁺·Bᵀ and the reference term likewise, so what the
// offset absorbs (the child's reference noise) stays out of the structure's σ, and the
// offset's own gauge directions are never counted as undetermined structure.
void EliminateNuisance(int nuisance, Eigen::MatrixXd* h, Eigen::MatrixXd* reference) {
  const int m = static_cast<int>(h->rows()) - nuisance, k = nuisance;
  const Eigen::MatrixXd c_inverse = PseudoInverse(h->bottomRightCorner(k, k));
  const Eigen::MatrixXd b = h->topRightCorner(m, k);
  const Eigen::MatrixXd reduced = h->topLeftCorner(m, m) - b * c_inverse * b.transpose();
  const Eigen::MatrixXd reduced_reference =
      reference->topRows(m) - b * c_inverse * reference->bottomRows(k);
  *h = reduced;
  *reference = reduced_reference;
}

// The segment poses' per-frame noise (σ_ω², σ_t²) that explains the `observed` residuals through
// the `moments`, neither negative.
Eigen::Vector2d PoseNoise(const Eigen::Matrix2d& moments, const Eigen::Vector2d& observed) {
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
  return noise;
}

// The σ's JointUncertainty reports, from the covariance of the structure's tangent step.
void Summarise(JointType type, const Eigen::MatrixXd& covariance,
               const std::array<Eigen::Vector3d, 2>& axes_world, JointUncertainty* out) {
  switch (type) {
    case JointType::kSpherical:
    case JointType::kUniversal: {
      Eigen::VectorXd direction;
      out->centre_m = LargestSigma(covariance.topLeftCorner(3, 3), &direction);
      out->centre_direction = direction.head<3>();
      if (type == JointType::kUniversal) {
        // The step's last three are the world rotation vector ω that turns both axes: g ← g + ω×g.
        const Eigen::Matrix3d omega = covariance.block(3, 3, 3, 3);
        for (const Eigen::Vector3d& g : axes_world) {
          out->axes_rad.push_back(LargestSigma(Cross(g) * omega * Cross(g).transpose()));
        }
      }
      break;
    }
    case JointType::kRevolute:
      out->line_m = LargestSigma(covariance.topLeftCorner(2, 2));
      out->axes_rad.push_back(LargestSigma(covariance.bottomRightCorner(2, 2)));
      break;
    case JointType::kRigid:
      break;
  }
}

}  // namespace

StructureBlocks StructureAtSolution(JointType type, const double* rotation, const double* line,
                                    bool child_offset) {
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
  structure.nuisance = child_offset ? 6 : 0;
  if (!child_offset) {
    // A constant block carries no information: drop its columns from the tangent.
    structure.tangent.conservativeResize(Eigen::NoChange, own.cols());
  }
  return structure;
}

JointUncertainty MeasureUncertainty(JointType type, const StructureBlocks& structure,
                                    const std::vector<SampleBlock>& samples,
                                    const PreparedJoint& at_solution,
                                    const ceres::LossFunction* loss,
                                    const std::array<Eigen::Vector3d, 2>& axes_world,
                                    const Eigen::Vector3d& p_parent, const Eigen::Vector3d& p_child,
                                    double dual_weight, double all_squares) {
  JointUncertainty out;
  const int dof = DegreesOfFreedom(type);
  const int p = static_cast<int>(structure.tangent.cols());
  const std::size_t n = samples.size();
  const double redundancy = 8.0 * n - p - static_cast<double>(n) * dof;
  if (redundancy <= 0) return out;

  const SampleModel model{
      at_solution, NonzeroEntries(structure.tangent), dof, p, loss, p_parent, p_child, dual_weight};
  SampleSums sums = SumSamples(samples, model);
  Eigen::MatrixXd h = sums.h.topLeftCorner(p, p).selfadjointView<Eigen::Lower>();
  Eigen::MatrixXd reference = sums.reference.topRows(p);
  const double variance = (all_squares >= 0 ? all_squares : sums.weighted_squares) / redundancy;
  if (structure.nuisance > 0) EliminateNuisance(structure.nuisance, &h, &reference);
  const Eigen::MatrixXd h_inverse = PseudoInverse(h, &out.undetermined_directions);
  // Per-frame noise, white over the samples, averages down as σ²·H⁺ ...
  Eigen::MatrixXd covariance = variance * h_inverse;
  // ... but the reference frame's noise is in every sample alike and does not. With the segment
  // poses' per-frame noise (σ_ω², σ_t²) estimated from the residuals (corrected for the
  // structure's share of the parameters), the same noise on both reference poses moves the
  // structure by H⁺·Σᵢ JₛᵀQᵢGᵢ·e.
  sums.observed *= (8.0 * n - static_cast<double>(n) * dof) / redundancy;
  const Eigen::Vector2d noise = PoseNoise(sums.moments, sums.observed);
  Eigen::Matrix<double, 12, 1> pose_variance;
  for (int k = 0; k < 12; ++k) pose_variance[k] = noise[(k % 6) < 3 ? 0 : 1];
  const Eigen::MatrixXd sensitivity = h_inverse * reference;
  covariance += sensitivity * pose_variance.asDiagonal() * sensitivity.transpose();
  Summarise(type, covariance, axes_world, &out);
  return out;
}

}  // namespace humsynth::synth::internal
