// The closed-form residual and derivatives the projected solver runs on (synth/src/internal):
// the residual against the public joint model, the derivatives against central differences,
// and the per-sample angle solve against the optimality condition.

#include "synthesis/internal/joint_residual.h"

#include <gtest/gtest.h>
#include <humsynth/synth/model/joint_models.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "synthesis/internal/projected_samples_cost.h"
#include "support/test_support.h"

namespace humsynth::synth::internal {
namespace {

// One random instance of a joint's parameters, with storage the JointParameters point into.
struct Instance {
  std::vector<double> structure;  // centre, or the line (point, direction)
  double rotation[4] = {1, 0, 0, 0};
  JointParameters p;
  std::vector<double> theta;
  ResidualVector data;
};

Instance MakeInstance(JointType type, testing::Sampler& sample) {
  Instance in;
  in.p.type = type;
  in.p.dual_weight = 2.5;  // not 1, so the weighting of the dual rows is exercised
  const Eigen::Vector3d point = sample.Vector(0.2);
  in.structure = {point.x(), point.y(), point.z()};
  const std::vector<Eigen::Vector3d> triad = sample.Triad();
  for (int k = 0; k < 3; ++k) in.p.axes[k] = triad[k];
  if (type == JointType::kRevolute) {
    const Eigen::Vector3d d = sample.UnitVector();
    in.structure.insert(in.structure.end(), {d.x(), d.y(), d.z()});
    in.p.across = {d.unitOrthogonal(), d.cross(d.unitOrthogonal())};
  }
  if (type == JointType::kUniversal) {
    const Eigen::Quaterniond q = sample.Rotation();
    in.rotation[0] = q.w();
    in.rotation[1] = q.x();
    in.rotation[2] = q.y();
    in.rotation[3] = q.z();
  }
  // A turn of a few degrees and a translation of centimetres: the offsets the fit meets.
  for (int k = 0; k < 2; ++k) in.p.offset[k] = sample.Uniform(-0.1, 0.1);
  for (int k = 3; k < 6; ++k) in.p.offset[k] = sample.Uniform(-0.03, 0.03);
  for (int k = 0; k < DegreesOfFreedom(type); ++k) in.theta.push_back(sample.Uniform(-1.5, 1.5));
  for (int k = 0; k < 8; ++k) in.data[k] = sample.Uniform(-1, 1);
  in.p.centre = in.structure.data();
  in.p.rotation = in.rotation;
  return in;
}

// The model by the public API: J(θ) of a Joint, times K = (q(ω), ½t·q(ω)), with ω the turn
// OffsetRotation (synthesis/internal/child_offset.h) gives.
ResidualVector PublicResidual(const Instance& in) {
  Joint joint;
  joint.type = in.p.type;
  joint.center = Eigen::Vector3d(in.structure[0], in.structure[1], in.structure[2]);
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  switch (in.p.type) {
    case JointType::kSpherical:
      joint.axes = {in.p.axes[0], in.p.axes[1], in.p.axes[2]};
      break;
    case JointType::kUniversal: {
      const Eigen::Quaterniond q(in.rotation[0], in.rotation[1], in.rotation[2], in.rotation[3]);
      joint.axes = {q * in.p.axes[0], q * in.p.axes[1]};
      omega = joint.axes[0].cross(joint.axes[1]) * in.p.offset[0];
      break;
    }
    case JointType::kRevolute: {
      const Eigen::Vector3d d(in.structure[3], in.structure[4], in.structure[5]);
      joint.axes = {d};
      const Eigen::Vector3d w = in.p.across[0] * in.p.offset[0] + in.p.across[1] * in.p.offset[1];
      omega = w - d * d.dot(w);
      break;
    }
    case JointType::kRigid:
      break;
  }
  const Eigen::Quaterniond turn =
      omega.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(omega.norm(), omega.normalized()))
                       : Eigen::Quaterniond::Identity();
  const DualQuaterniond k = DualQuaterniond::FromRotationTranslation(
      turn, Eigen::Vector3d(in.p.offset[3], in.p.offset[4], in.p.offset[5]));
  ResidualVector r = (joint.Displacement(in.theta.data()) * k).vector8() - in.data;
  r.tail<4>() *= in.p.dual_weight;
  return r;
}

constexpr JointType kTypes[] = {JointType::kRevolute, JointType::kUniversal, JointType::kSpherical};

TEST(JointResidual, EqualsThePublicJointModel) {
  testing::Sampler sample;
  for (JointType type : kTypes) {
    for (int trial = 0; trial < 20; ++trial) {
      Instance in = MakeInstance(type, sample);
      ResidualVector r;
      EvaluateJointResidual(PrepareJoint(in.p), in.data, in.theta.data(), &r, nullptr, nullptr);
      // Two routes through ~10 products of unit-size numbers: rounding, a few 1e-16.
      EXPECT_LE((r - PublicResidual(in)).norm(), 1e-13) << JointTypeName(type) << " " << trial;
    }
  }
}

TEST(JointResidual, DerivativesMatchCentralDifferences) {
  // Step 1e-6 on unit-size parameters: truncation error ~h²·|r'''|/6 ≈ 1e-13 and rounding
  // ~1e-16/h = 1e-10, so 1e-8 leaves two orders of margin; a wrong term is O(1e-2) or more.
  constexpr double kStep = 1e-6, kTolerance = 1e-8;
  testing::Sampler sample;
  for (JointType type : kTypes) {
    SCOPED_TRACE(JointTypeName(type));
    for (int trial = 0; trial < 10; ++trial) {
      Instance in = MakeInstance(type, sample);
      ResidualVector r;
      AngleJacobian d_theta;
      StructureJacobian d_structure;
      EvaluateJointResidual(PrepareJoint(in.p), in.data, in.theta.data(), &r, &d_theta,
                            &d_structure);
      auto difference = [&](double* value) {
        const double keep = *value;
        ResidualVector plus, minus;
        *value = keep + kStep;
        EvaluateJointResidual(PrepareJoint(in.p), in.data, in.theta.data(), &plus, nullptr,
                              nullptr);
        *value = keep - kStep;
        EvaluateJointResidual(PrepareJoint(in.p), in.data, in.theta.data(), &minus, nullptr,
                              nullptr);
        *value = keep;
        return ResidualVector((plus - minus) / (2 * kStep));
      };
      for (int k = 0; k < DegreesOfFreedom(type); ++k) {
        EXPECT_LE((difference(&in.theta[k]) - d_theta.col(k)).norm(), kTolerance) << "θ" << k;
      }
      std::vector<double*> ambient;
      for (double& v : in.structure) ambient.push_back(&v);
      if (type == JointType::kUniversal) {
        for (double& v : in.rotation) ambient.push_back(&v);
      }
      for (double& v : in.p.offset) ambient.push_back(&v);
      ASSERT_EQ(static_cast<int>(ambient.size()), StructureAmbientSize(type) + 6);
      for (std::size_t k = 0; k < ambient.size(); ++k) {
        EXPECT_LE((difference(ambient[k]) - d_structure.col(k)).norm(), kTolerance)
            << "ambient parameter " << k;
      }
    }
  }
}

TEST(JointResidual, SampleAnglesReachTheOptimumFromAFarStart) {
  testing::Sampler sample;
  for (JointType type : kTypes) {
    SCOPED_TRACE(JointTypeName(type));
    for (int trial = 0; trial < 10; ++trial) {
      Instance in = MakeInstance(type, sample);
      // Data the model reaches exactly at the instance's angles, then noise of 1e-3 (the size of
      // capture misfit) so the optimum has a residual.
      const std::vector<double> truth = in.theta;
      in.data.setZero();
      ResidualVector exact;
      EvaluateJointResidual(PrepareJoint(in.p), in.data, truth.data(), &exact, nullptr, nullptr);
      in.data = exact;
      in.data.tail<4>() /= in.p.dual_weight;
      for (int k = 0; k < 8; ++k) in.data[k] += sample.Uniform(-1e-3, 1e-3);
      for (double& t : in.theta) t += 0.3;  // a start 17° away on every hinge
      ASSERT_TRUE(SolveSampleAngles(PrepareJoint(in.p), in.data, in.theta.data()));
      ResidualVector r;
      AngleJacobian j = AngleJacobian::Zero();  // (columns past dof stay zero)
      EvaluateJointResidual(PrepareJoint(in.p), in.data, in.theta.data(), &r, &j, nullptr);
      const int dof = DegreesOfFreedom(type);
      // Optimality: the gradient Jᵀr vanishes; the solve stops once the error left is below
      // ~1e-9 rad, which leaves a gradient of |J|²·1e-9 ≲ 1e-8.
      EXPECT_LE((j.transpose() * r).norm(), 1e-8);
      // And it is the optimum near the truth: 1e-3 of noise moves the angles by ~1e-3.
      for (int k = 0; k < dof; ++k) EXPECT_NEAR(in.theta[k], truth[k], 1e-2);
    }
  }
}

// The solved angles at a structure moved by h from where the cost last evaluated, the angles'
// first-order prediction there (ProjectedSamplesCost::PredictAnglesAt), and how far the solve
// moved them; on samples of a joint of `type` whose data carry `noise` per coefficient.
struct Prediction {
  double error = 0.0;  // max |predicted − solved|
  double moved = 0.0;  // max |solved − solved at the start|
};
Prediction PredictAfterMove(JointType type, double noise, double h) {
  testing::Sampler sample;
  Instance in = MakeInstance(type, sample);
  const std::vector<int> used = OffsetParameters(type);
  for (int k = 0; k < 6; ++k) {
    if (std::find(used.begin(), used.end(), k) == used.end()) in.p.offset[k] = 0.0;
  }
  ProjectedSamples samples;
  samples.fixed = in.p;
  std::vector<double> angles;
  const int dof = DegreesOfFreedom(type);
  constexpr int kSamples = 20;
  for (int i = 0; i < kSamples; ++i) {
    std::vector<double> theta;
    for (int k = 0; k < dof; ++k) theta.push_back(sample.Uniform(-1.2, 1.2));
    ResidualVector exact;
    EvaluateJointResidual(PrepareJoint(in.p), ResidualVector::Zero(), theta.data(), &exact, nullptr,
                          nullptr);
    exact.tail<4>() /= in.p.dual_weight;
    for (int k = 0; k < 8; ++k) exact[k] += sample.Uniform(-noise, noise);
    samples.data.push_back(exact);
    samples.angle_offset.push_back(angles.size());
    angles.insert(angles.end(), theta.begin(), theta.end());
  }
  samples.angles = angles.data();
  const ProjectedSamplesCost cost(&samples, 0, kSamples, /*compressed=*/true);
  // The structure blocks (StructureBlockSizes order) at the instance, then moved by h along a
  // fixed direction, unit vectors kept unit (the solver's manifolds do the same).
  std::vector<double> start_x = in.structure;
  if (type == JointType::kUniversal) start_x.insert(start_x.end(), in.rotation, in.rotation + 4);
  for (int k : used) start_x.push_back(in.p.offset[k]);
  std::vector<double> x = start_x;
  const std::vector<int> sizes = StructureBlockSizes(type);
  std::vector<const double*> blocks;
  for (std::size_t b = 0, first = 0; b < sizes.size(); first += sizes[b], ++b) {
    blocks.push_back(x.data() + first);
  }
  auto move = [&](double by) {
    for (std::size_t k = 0; k < x.size(); ++k) {
      x[k] = start_x[k] + by * (k % 2 ? -1.0 : 1.0) * (k % 3 + 1) / 3.0;
    }
    if (type == JointType::kUniversal) Eigen::Map<Eigen::Vector4d>(x.data() + 3).normalize();
    if (type == JointType::kRevolute) Eigen::Map<Eigen::Vector3d>(x.data() + 3).normalize();
  };
  move(0.0);
  std::vector<double> residuals(cost.num_residuals());
  EXPECT_TRUE(cost.Evaluate(blocks.data(), residuals.data(), nullptr));  // solves the angles
  const std::vector<double> start = angles;
  move(h);
  EXPECT_EQ(cost.PredictAnglesAt(blocks.data(), INFINITY), 0);  // predict only
  const std::vector<double> predicted = angles;
  EXPECT_TRUE(cost.SolveAnglesAt(blocks.data()));  // from the prediction: PredictAnglesAt forgot
  Prediction out;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    out.error = std::max(out.error, std::abs(predicted[i] - angles[i]));
    out.moved = std::max(out.moved, std::abs(angles[i] - start[i]));
  }
  return out;
}

TEST(ProjectedSamplesCost, PredictedAnglesAreTheSolvedOnesToSecondOrderOnExactData) {
  // SolveJoint ends a long fit by one Gauss–Newton step and moves every sample's angles to
  // their first-order prediction instead of solving them again. On exact data the Gauss–Newton
  // response −(JθᵀJθ)⁻¹JθᵀJₛ is the true derivative, so what is left is second order in h:
  // ~1e-6 for a move of 1e-3, and doubling h must quadruple it (3–5×, the h³ term aside).
  for (JointType type : kTypes) {
    SCOPED_TRACE(JointTypeName(type));
    const Prediction once = PredictAfterMove(type, 0.0, 1e-3),
                     twice = PredictAfterMove(type, 0.0, 2e-3);
    EXPECT_GT(once.moved, 1e-4);
    EXPECT_LT(once.error, 1e-2 * once.moved);
    EXPECT_GT(twice.error / once.error, 3.0);
    EXPECT_LT(twice.error / once.error, 5.0);
  }
}

TEST(ProjectedSamplesCost, PredictedAnglesAreOffByTheResidualsShareOnNoisyData) {
  // With a residual r the response leaves out the terms r·∂²r, of relative size |r| (≈2e-3 at
  // 1e-3 per coefficient) times the model's curvature (a few): the prediction is then off by
  // ~1 % of the move, whatever its size (measured 1.3 %), so a step of a few σ (angles moving
  // ~1e-4 rad) leaves ~1e-6 rad, far below the noise. Bound 5 %; and first order it is: ten
  // times the move, ten times the error (not a hundred).
  for (JointType type : kTypes) {
    SCOPED_TRACE(JointTypeName(type));
    const Prediction small = PredictAfterMove(type, 1e-3, 1e-4),
                     large = PredictAfterMove(type, 1e-3, 1e-3);
    EXPECT_LT(small.error, 5e-2 * small.moved);
    EXPECT_LT(large.error, 5e-2 * large.moved);
    EXPECT_GT(large.error / small.error, 7.0);
    EXPECT_LT(large.error / small.error, 14.0);
  }
}

}  // namespace
}  // namespace humsynth::synth::internal
