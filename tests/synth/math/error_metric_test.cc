#include <gtest/gtest.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/model/joint_models.h>

#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using humsynth::testing::Sampler;

DualQuaterniond RotationZ(double theta, const Eigen::Vector3d& through = Eigen::Vector3d::Zero()) {
  return RevoluteDisplacement<double>(through, Eigen::Vector3d::UnitZ(), theta);
}

TEST(PaperError, ZeroForTheSameDisplacementOfEitherSign) {
  Sampler sampler;
  for (int i = 0; i < 50; ++i) {
    const DualQuaterniond q = sampler.Displacement();
    EXPECT_EQ(PaperError(q, q), 0.0);
    EXPECT_EQ(PaperError(q, -q), 0.0);
  }
}

TEST(PaperError, RotationAboutTheOrigin) {
  // Identity vs a turn by θ about z through the origin: the real parts differ by
  // (cos θ/2 − 1, 0, 0, sin θ/2), whose length is 2·sin(θ/4); the dual parts are both 0.
  for (double theta : {0.01, 0.5, 1.0, 2.5}) {
    EXPECT_NEAR(PaperError(DualQuaterniond::Identity(), RotationZ(theta)), 2 * std::sin(theta / 4),
                1e-15);
  }
}

TEST(PaperError, PureTranslationIsHalfTheDistance) {
  // d = ½·t·r, so ε = |t|/2 for two pure translations t apart.
  const Eigen::Vector3d t(0.003, -0.004, 0.012);
  EXPECT_NEAR(PaperError(DualQuaterniond::Identity(), DualQuaterniond::FromTranslation(t)),
              t.norm() / 2, 1e-17);
}

TEST(PaperError, IsNotBiInvariant) {
  // Sect. IV-D: moving the world origin changes ε for the same pair of motions; the rotation
  // error does not change and the position error of a body point does not either.
  const DualQuaterniond a = RotationZ(0.2, {0.0, 0.0, 0.0});
  const DualQuaterniond b = RotationZ(0.25, {0.0, 0.0, 0.0});
  const DualQuaterniond shift = DualQuaterniond::FromTranslation({3.0, 0.0, 0.0});
  const DualQuaterniond a_shifted = shift * a * shift.conjugate();
  const DualQuaterniond b_shifted = shift * b * shift.conjugate();
  EXPECT_GT(std::abs(PaperError(a, b) - PaperError(a_shifted, b_shifted)), 1e-3);
  EXPECT_NEAR(RotationError(a, b), RotationError(a_shifted, b_shifted), 1e-15);
  const Eigen::Vector3d p(0.5, 0.2, 1.0);
  EXPECT_NEAR(PositionError(a, b, p), PositionError(a_shifted, b_shifted, shift.transformPoint(p)),
              1e-15);
}

TEST(RotationError, IsTheAngleBetween) {
  EXPECT_NEAR(RotationError(RotationZ(0.3), RotationZ(1.0)), 0.7, 1e-15);
  // Beyond π the shorter way round is reported.
  EXPECT_NEAR(RotationError(DualQuaterniond::Identity(), RotationZ(1.5 * M_PI)), 0.5 * M_PI, 1e-15);
  // The sign of the quaternion does not matter.
  EXPECT_NEAR(RotationError(RotationZ(0.3), -RotationZ(1.0)), 0.7, 1e-15);
}

TEST(PositionError, IsTheChordOfAPointOnTheTurn) {
  // A point ρ from the axis moves along a chord of length 2ρ·sin(θ/2).
  const Eigen::Vector3d centre(0.1, 0.2, 0.0);
  const double rho = 0.4;
  const Eigen::Vector3d point = centre + Eigen::Vector3d(0.0, rho, 0.9);
  for (double theta : {0.1, 1.0, 3.0}) {
    EXPECT_NEAR(PositionError(DualQuaterniond::Identity(), RotationZ(theta, centre), point),
                2 * rho * std::sin(theta / 2), 1e-15);
  }
  // A point on the axis does not move at all.
  EXPECT_NEAR(PositionError(DualQuaterniond::Identity(), RotationZ(1.0, centre), centre), 0.0,
              1e-16);
}

TEST(CompareDisplacements, BundlesTheThree) {
  const DualQuaterniond q = RotationZ(0.4, {0.2, 0.0, 0.0});
  const DualQuaterniond p = DualQuaterniond::FromTranslation({0.0, 0.01, 0.0}) * q;
  const DisplacementError e = CompareDisplacements(q, p, {1.0, 1.0, 1.0});
  EXPECT_EQ(e.dq, PaperError(q, p));
  EXPECT_NEAR(e.position_m, 0.01, 1e-15);
  EXPECT_NEAR(e.rotation_rad, 0.0, 1e-15);
}

TEST(ErrorStatistics, RmsAndMax) {
  ErrorStatistics stats;
  EXPECT_EQ(stats.Rms(), 0.0);
  EXPECT_EQ(stats.count(), 0u);
  stats.Add(3.0);
  stats.Add(4.0);
  EXPECT_EQ(stats.count(), 2u);
  EXPECT_DOUBLE_EQ(stats.Rms(), std::sqrt(12.5));
  EXPECT_EQ(stats.max(), 4.0);
}

}  // namespace
}  // namespace humsynth::synth
