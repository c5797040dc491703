// The dual-quaternion types with Ceres Jets: they compile, and their derivatives agree with
// central finite differences (what the synthesis will rely on).

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/joint_models.h>

#include <functional>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using humsynth::testing::Sampler;

constexpr int kN = 6;
using Jet = ceres::Jet<double, kN>;

// Central differences with step h have truncation error ~h²·|f'''|/6 and rounding ~eps·|f|/h.
// With |f| and its derivatives of order 1 and h = 1e-6: 1e-12 + 2e-10, so 1e-8 is a safe bound
// that still catches any wrong derivative (those are off by O(1)).
constexpr double kStep = 1e-6;
constexpr double kFdTol = 1e-8;

using Function = std::function<Eigen::Matrix<Jet, 8, 1>(const Eigen::Matrix<Jet, kN, 1>&)>;

void ExpectJacobianMatchesFiniteDifferences(const Function& f,
                                            const Eigen::Matrix<double, kN, 1>& x) {
  Eigen::Matrix<Jet, kN, 1> xj;
  for (int i = 0; i < kN; ++i) xj[i] = Jet(x[i], i);
  const Eigen::Matrix<Jet, 8, 1> y = f(xj);
  for (int i = 0; i < kN; ++i) {
    Eigen::Matrix<Jet, kN, 1> plus, minus;
    for (int j = 0; j < kN; ++j) {
      plus[j] = Jet(x[j] + (i == j ? kStep : 0.0));
      minus[j] = Jet(x[j] - (i == j ? kStep : 0.0));
    }
    const auto fp = f(plus);
    const auto fm = f(minus);
    for (int k = 0; k < 8; ++k) {
      const double fd = (fp[k].a - fm[k].a) / (2 * kStep);
      EXPECT_NEAR(y[k].v[i], fd, kFdTol) << "output " << k << ", input " << i;
    }
  }
}

TEST(DualQuaternionJet, ExpDerivativeMatchesFiniteDifferences) {
  const Function f = [](const Eigen::Matrix<Jet, kN, 1>& xi) {
    return DualQuaternion<Jet>::exp(xi).vector8();
  };
  Sampler sampler;
  for (int i = 0; i < 20; ++i) {
    Eigen::Matrix<double, kN, 1> xi;
    xi << sampler.Vector(1.0), sampler.Vector(1.0);
    ExpectJacobianMatchesFiniteDifferences(f, xi);
  }
  // At the origin the series branch is taken; its derivative must be right too. The finite
  // difference steps stay inside the series branch (|a|² ≤ 3e-12).
  ExpectJacobianMatchesFiniteDifferences(f, Eigen::Matrix<double, kN, 1>::Zero());
}

TEST(DualQuaternionJet, ChainOfClosedFormsDerivative) {
  // An S-T joint pair with fixed geometry, differentiated in its five angles plus the T centre's
  // x coordinate: the kind of residual the synthesis minimises.
  Sampler sampler;
  const auto s = sampler.Triad();
  const auto t = sampler.Triad();
  const Eigen::Vector3d cs = sampler.Vector(1.0);
  const Eigen::Vector3d ct = sampler.Vector(1.0);
  const Function f = [&](const Eigen::Matrix<Jet, kN, 1>& x) {
    auto J = [](const Eigen::Vector3d& v) { return Vector3<Jet>(v.cast<Jet>()); };
    const Vector3<Jet> ct_j(x[5], Jet(ct.y()), Jet(ct.z()));
    const DualQuaternion<Jet> q =
        SphericalDisplacement(J(cs), J(s[0]), J(s[1]), J(s[2]), x[0], x[1], x[2]) *
        UniversalDisplacement(ct_j, J(t[0]), J(t[1]), x[3], x[4]);
    return q.vector8();
  };
  for (int i = 0; i < 20; ++i) {
    Eigen::Matrix<double, kN, 1> x;
    x << sampler.Uniform(-3, 3), sampler.Uniform(-3, 3), sampler.Uniform(-3, 3),
        sampler.Uniform(-3, 3), sampler.Uniform(-3, 3), ct.x();
    ExpectJacobianMatchesFiniteDifferences(f, x);
  }
}

TEST(DualQuaternionJet, LogAndNormalizeCompile) {
  // log(), normalized(), inverse() and toScrew() instantiate with Jets and agree with double.
  Sampler sampler;
  const DualQuaterniond q = sampler.Displacement();
  const DualQuaternion<Jet> qj = q.cast<Jet>();
  const auto log_j = qj.log();
  const auto log_d = q.log();
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(log_j[k].a, log_d[k], 1e-15);
  EXPECT_NEAR((qj * qj.inverse()).real().w().a, 1.0, 1e-15);
  EXPECT_NEAR(qj.normalized().norm().real.a, 1.0, 1e-15);
  EXPECT_NEAR(qj.toScrew().angle.a, q.toScrew().angle, 1e-15);
}

}  // namespace
}  // namespace humsynth::synth
