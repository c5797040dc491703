#include <gtest/gtest.h>
#include <humsynth/synth/math/dual_quaternion.h>

#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using humsynth::testing::DisplacementSample;
using humsynth::testing::DqNear;
using humsynth::testing::MatrixNear;
using humsynth::testing::SameDisplacement;
using humsynth::testing::Sampler;

// Tolerances. Sample translations lie in a 4 m cube, so coefficients are at most ~2 and a product
// of three has magnitude ≤ ~8. Each product coefficient is a sum of 4–8 rounded terms, so a few
// products lose at most ~50·eps·8 ≈ 1e-13. Conversions that go through a rotation matrix and back
// (Eigen's quaternion from matrix) add a handful of eps: the same bound covers them.
constexpr double kProductTol = 1e-13;
// exp/log and screw extraction use atan2, sin/cos and a division by sin(θ/2) ≥ sin(0.05) for the
// angles sampled: about 20·eps / 0.05 ≈ 1e-13 per unit of lever arm (≤ 3.5 m), so 1e-12.
constexpr double kTranscendentalTol = 1e-12;

TEST(DualQuaternion, DefaultIsIdentity) {
  const DualQuaterniond q;
  EXPECT_TRUE(DqNear(q,
                     DualQuaterniond::FromVector8(
                         (Eigen::Matrix<double, 8, 1>() << 1, 0, 0, 0, 0, 0, 0, 0).finished()),
                     0.0));
}

TEST(DualQuaternion, Vector8OrderIsScalarFirstRealThenDual) {
  // r = w + xi + yj + zk with w=1..z=4; d = 5..8: the paper's s0..s7 (Eq. (2)).
  const DualQuaterniond q(Eigen::Quaterniond(1, 2, 3, 4), Eigen::Quaterniond(5, 6, 7, 8));
  Eigen::Matrix<double, 8, 1> expected;
  expected << 1, 2, 3, 4, 5, 6, 7, 8;
  EXPECT_EQ(q.vector8(), expected);
  EXPECT_EQ(DualQuaterniond::FromVector8(expected).vector8(), expected);
}

TEST(DualQuaternion, ProductIsAssociative) {
  const auto sample = DisplacementSample();
  for (std::size_t i = 0; i + 2 < sample.size(); ++i) {
    const auto& a = sample[i];
    const auto& b = sample[i + 1];
    const auto& c = sample[i + 2];
    EXPECT_TRUE(DqNear((a * b) * c, a * (b * c), kProductTol)) << "sample " << i;
  }
}

TEST(DualQuaternion, IdentityIsNeutral) {
  for (const auto& q : DisplacementSample()) {
    EXPECT_TRUE(DqNear(q * DualQuaterniond::Identity(), q, 0.0));
    EXPECT_TRUE(DqNear(DualQuaterniond::Identity() * q, q, 0.0));
  }
}

TEST(DualQuaternion, ProductKeepsUnitNorm) {
  const auto sample = DisplacementSample();
  for (std::size_t i = 0; i + 1 < sample.size(); ++i) {
    const DualNumber<double> n = (sample[i] * sample[i + 1]).norm();
    EXPECT_NEAR(n.real, 1.0, 1e-15) << "sample " << i;  // a few eps: unit factors, 4-term sums
    EXPECT_NEAR(n.dual, 0.0, kProductTol) << "sample " << i;
  }
}

TEST(DualQuaternion, ConjugatesOfAProduct) {
  const auto sample = DisplacementSample();
  for (std::size_t i = 0; i + 1 < sample.size(); ++i) {
    const auto& a = sample[i];
    const auto& b = sample[i + 1];
    // The quaternion and the combined conjugate reverse the order; the dual conjugate is an
    // automorphism of the algebra and keeps it.
    EXPECT_TRUE(DqNear((a * b).conjugate(), b.conjugate() * a.conjugate(), kProductTol));
    EXPECT_TRUE(DqNear((a * b).combinedConjugate(), b.combinedConjugate() * a.combinedConjugate(),
                       kProductTol));
    EXPECT_TRUE(
        DqNear((a * b).dualConjugate(), a.dualConjugate() * b.dualConjugate(), kProductTol));
  }
}

TEST(DualQuaternion, ConjugateTimesSelfIsSquaredNorm) {
  Sampler sampler;
  for (int i = 0; i < 50; ++i) {
    // Deliberately not unit: scale and skew the dual part.
    const DualQuaterniond q =
        sampler.Displacement() * sampler.Uniform(0.5, 2.0) +
        DualQuaterniond(Eigen::Quaterniond(0, 0, 0, 0),
                        Eigen::Quaterniond(sampler.Uniform(-1, 1), 0.1, 0, 0));
    const DualNumber<double> n2 = q.squaredNorm();
    const DualQuaterniond expected(Eigen::Quaterniond(n2.real, 0, 0, 0),
                                   Eigen::Quaterniond(n2.dual, 0, 0, 0));
    EXPECT_TRUE(DqNear(q * q.conjugate(), expected, kProductTol * 4));  // factors up to 2x larger
  }
}

TEST(DualQuaternion, InverseOfUnitIsConjugate) {
  for (const auto& q : DisplacementSample()) {
    EXPECT_TRUE(DqNear(q.inverse(), q.conjugate(), kProductTol));
    EXPECT_TRUE(DqNear(q * q.inverse(), DualQuaterniond::Identity(), kProductTol));
  }
}

TEST(DualQuaternion, InverseOfNonUnit) {
  Sampler sampler;
  for (int i = 0; i < 50; ++i) {
    const DualQuaterniond q = sampler.Displacement() * sampler.Uniform(0.3, 3.0);
    EXPECT_TRUE(DqNear(q * q.inverse(), DualQuaterniond::Identity(), kProductTol));
    EXPECT_TRUE(DqNear(q.inverse() * q, DualQuaterniond::Identity(), kProductTol));
  }
}

TEST(DualQuaternion, NormalizedIsUnitAndKeepsTheDisplacement) {
  Sampler sampler;
  for (int i = 0; i < 50; ++i) {
    const DualQuaterniond unit = sampler.Displacement();
    // A scaled copy with a dual part pushed off ⟨r,d⟩ = 0, as rounding or a solver step leaves it.
    const DualQuaterniond drifted =
        DualQuaterniond(unit.real(),
                        Eigen::Quaterniond(unit.dual().coeffs() + 0.01 * unit.real().coeffs())) *
        sampler.Uniform(0.5, 2.0);
    const DualQuaterniond n = drifted.normalized();
    EXPECT_NEAR(n.norm().real, 1.0, 1e-15);
    EXPECT_NEAR(n.norm().dual, 0.0, kProductTol);
    // Removing the drift along r restores the original displacement exactly.
    EXPECT_TRUE(DqNear(n, unit, kProductTol));
    EXPECT_TRUE(DqNear(unit.normalized(), unit, kProductTol));
  }
}

TEST(DualQuaternion, RoundTripThroughIsometry) {
  for (const auto& q : DisplacementSample()) {
    const Eigen::Isometry3d pose = q.toIsometry();
    EXPECT_TRUE(SameDisplacement(DualQuaterniond::FromIsometry(pose), q, kProductTol));
    EXPECT_TRUE(MatrixNear(q.translation(), pose.translation(), kProductTol));
    EXPECT_TRUE(
        MatrixNear(DualQuaterniond::FromIsometry(pose).toMatrix4(), pose.matrix(), kProductTol));
  }
}

TEST(DualQuaternion, MatchesIsometryArithmetic) {
  Sampler sampler;
  for (int i = 0; i < 200; ++i) {
    Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
    a.linear() = sampler.Rotation().toRotationMatrix();
    a.translation() = sampler.Vector(2.0);
    Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
    b.linear() = sampler.Rotation().toRotationMatrix();
    b.translation() = sampler.Vector(2.0);
    const DualQuaterniond qa = DualQuaterniond::FromIsometry(a);
    const DualQuaterniond qb = DualQuaterniond::FromIsometry(b);
    EXPECT_TRUE(MatrixNear((qa * qb).toMatrix4(), (a * b).matrix(), kProductTol));
    EXPECT_TRUE(MatrixNear(qa.inverse().toMatrix4(), a.inverse().matrix(), kProductTol));
    const Eigen::Vector3d p = sampler.Vector(1.5);
    EXPECT_TRUE(MatrixNear(qa.transformPoint(p), a * p, kProductTol));
    EXPECT_TRUE(SameDisplacement(DualQuaterniond::FromMatrix4(a.matrix()), qa, kProductTol));
  }
}

TEST(DualQuaternion, TranslationIsTwiceDualTimesConjugate) {
  Sampler sampler;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond r = sampler.Rotation();
    const Eigen::Vector3d t = sampler.Vector(2.0);
    const DualQuaterniond q = DualQuaterniond::FromRotationTranslation(r, t);
    EXPECT_TRUE(MatrixNear(q.translation(), t, kProductTol));
    EXPECT_TRUE(MatrixNear(q.rotation().coeffs(), r.coeffs(), 0.0));
    // r + ε·½·t·r written out by hand.
    const Eigen::Quaterniond half_t_r = Eigen::Quaterniond(0, t.x(), t.y(), t.z()) * r;
    EXPECT_TRUE(MatrixNear(q.dual().coeffs(), 0.5 * half_t_r.coeffs(), kProductTol));
  }
}

TEST(DualQuaternion, PointTransformIsTheAlgebraicSandwich) {
  Sampler sampler;
  for (const auto& q : DisplacementSample()) {
    const Eigen::Vector3d p = sampler.Vector(1.5);
    const DualQuaterniond point(Eigen::Quaterniond(1, 0, 0, 0),
                                Eigen::Quaterniond(0, p.x(), p.y(), p.z()));
    const DualQuaterniond moved = q * point * q.combinedConjugate();
    EXPECT_TRUE(MatrixNear(moved.real().coeffs(), Eigen::Vector4d(0, 0, 0, 1), kProductTol));
    EXPECT_NEAR(moved.dual().w(), 0.0, kProductTol);
    EXPECT_TRUE(MatrixNear(moved.dual().vec(), q.transformPoint(p), kProductTol));
  }
}

TEST(DualQuaternion, LineTransformMatchesSandwichAndMovedPoints) {
  Sampler sampler;
  for (const auto& q : DisplacementSample()) {
    const Eigen::Vector3d p = sampler.Vector(1.0);
    const Line<double> line = Line<double>::ThroughPoint(p, sampler.UnitVector());
    const Line<double> moved = q.transformLine(line);
    // Q·(l + ε·m)·Q* acts on the Plücker dual vector.
    const DualQuaterniond plucker(
        Eigen::Quaterniond(0, line.direction.x(), line.direction.y(), line.direction.z()),
        Eigen::Quaterniond(0, line.moment.x(), line.moment.y(), line.moment.z()));
    const DualQuaterniond sandwich = q * plucker * q.conjugate();
    EXPECT_TRUE(MatrixNear(sandwich.real().vec(), moved.direction, kProductTol));
    EXPECT_TRUE(MatrixNear(sandwich.dual().vec(), moved.moment, kProductTol));
    // And it is the line through the moved points.
    const Line<double> through = Line<double>::ThroughPoint(
        q.transformPoint(p), q.transformPoint(p + line.direction) - q.transformPoint(p));
    EXPECT_TRUE(MatrixNear(moved.direction, through.direction, kProductTol));
    EXPECT_TRUE(MatrixNear(moved.moment, through.moment, kProductTol));
  }
}

TEST(Line, PointClosestToOriginAndDistance) {
  const Line<double> line = Line<double>::ThroughPoint({1, 2, 5}, {0, 0, 3});
  EXPECT_TRUE(MatrixNear(line.pointClosestToOrigin(), Eigen::Vector3d(1, 2, 0), 1e-15));
  EXPECT_NEAR(line.distanceTo({4, 6, -7}), 5.0, 1e-14);  // the 3-4-5 triangle, sideways
}

// The screw built the long way: translate along the axis by d after rotating by θ about the line
// through c.
Eigen::Isometry3d ScrewByHand(const Eigen::Vector3d& c, const Eigen::Vector3d& l, double theta,
                              double d) {
  return Eigen::Translation3d(d * l) * Eigen::Translation3d(c) * Eigen::AngleAxisd(theta, l) *
         Eigen::Translation3d(-c);
}

TEST(DualQuaternion, FromScrewIsThePapersScrewDisplacement) {
  Sampler sampler;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d c = sampler.Vector(1.0);
    const Eigen::Vector3d l = sampler.UnitVector();
    const double theta = sampler.Uniform(-2 * M_PI, 2 * M_PI);
    const double d = sampler.Uniform(-1.0, 1.0);
    const DualQuaterniond q =
        DualQuaterniond::FromScrew({Line<double>::ThroughPoint(c, l), theta, d});
    EXPECT_TRUE(MatrixNear(q.toMatrix4(), ScrewByHand(c, l, theta, d).matrix(), kProductTol));
    EXPECT_NEAR(q.norm().real, 1.0, 1e-15);
    EXPECT_NEAR(q.norm().dual, 0.0, 1e-15);
  }
}

TEST(DualQuaternion, ScrewRoundTrip) {
  Sampler sampler;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d c = sampler.Vector(1.0);
    const Line<double> axis = Line<double>::ThroughPoint(c, sampler.UnitVector());
    // Keep away from 0 and 2π, where the axis is undetermined (see toScrew()).
    const double theta = sampler.Uniform(0.1, 2 * M_PI - 0.1);
    const double d = sampler.Uniform(-1.0, 1.0);
    const Screw<double> screw = DualQuaterniond::FromScrew({axis, theta, d}).toScrew();
    EXPECT_TRUE(MatrixNear(screw.axis.direction, axis.direction, kTranscendentalTol));
    EXPECT_TRUE(MatrixNear(screw.axis.moment, axis.moment, kTranscendentalTol));
    EXPECT_NEAR(screw.angle, theta, kTranscendentalTol);
    EXPECT_NEAR(screw.translation, d, kTranscendentalTol);
    EXPECT_NEAR(screw.pitch(), d / theta, kTranscendentalTol);
  }
  for (const auto& q : DisplacementSample()) {
    EXPECT_TRUE(DqNear(DualQuaterniond::FromScrew(q.toScrew()), q, kTranscendentalTol));
  }
}

TEST(DualQuaternion, ScrewOfPureTranslationAndIdentity) {
  const Eigen::Vector3d t(0.3, -0.4, 1.2);
  const Screw<double> screw = DualQuaterniond::FromTranslation(t).toScrew();
  EXPECT_EQ(screw.angle, 0.0);
  EXPECT_NEAR(screw.translation, t.norm(), 1e-15);
  EXPECT_TRUE(MatrixNear(screw.axis.direction, t.normalized(), 1e-15));
  EXPECT_TRUE(std::isinf(screw.pitch()));
  const Screw<double> none = DualQuaterniond::Identity().toScrew();
  EXPECT_EQ(none.angle, 0.0);
  EXPECT_EQ(none.translation, 0.0);
  // −1 is a 2π turn: the same displacement, and the round trip keeps its sign.
  const DualQuaterniond minus = -DualQuaterniond::FromTranslation(t);
  EXPECT_TRUE(DqNear(DualQuaterniond::FromScrew(minus.toScrew()), minus, 1e-15));
}

TEST(DualQuaternion, ScrewAxisPointsOnlySlide) {
  Sampler sampler;
  for (int i = 0; i < 100; ++i) {
    const DualQuaterniond q = sampler.Displacement();
    const Screw<double> s = q.toScrew();
    const Eigen::Vector3d on_axis = s.axis.pointClosestToOrigin() + 0.7 * s.axis.direction;
    EXPECT_TRUE(MatrixNear(q.transformPoint(on_axis), on_axis + s.translation * s.axis.direction,
                           kTranscendentalTol));
  }
}

TEST(DualQuaternion, ExpOfLogIsTheSameDisplacement) {
  for (const auto& q : DisplacementSample()) {
    EXPECT_TRUE(SameDisplacement(DualQuaterniond::exp(q.log()), q, kTranscendentalTol));
  }
}

TEST(DualQuaternion, LogOfExpIsIdentityOnTheShortestScrews) {
  Sampler sampler;
  for (int i = 0; i < 200; ++i) {
    // |a| = half the rotation angle; log() returns angles in [0, π], so |a| < π/2.
    Eigen::Matrix<double, 6, 1> xi;
    xi << sampler.UnitVector() * sampler.Uniform(0.0, M_PI / 2 - 0.01), sampler.Vector(1.0);
    EXPECT_TRUE(MatrixNear(DualQuaterniond::exp(xi).log(), xi, kTranscendentalTol));
  }
}

TEST(DualQuaternion, ExpIsContinuousAcrossItsSeriesBranch) {
  // exp switches to a Taylor series at |a|² = 1e-8; both sides must agree to rounding.
  const Eigen::Vector3d axis = Eigen::Vector3d(2, -1, 0.5).normalized();
  const Eigen::Vector3d b(0.2, 0.7, -0.4);
  for (double scale : {1.0 - 1e-9, 1.0 + 1e-9}) {
    Eigen::Matrix<double, 6, 1> xi;
    xi << axis * (1e-4 * scale), b;
    const DualQuaterniond q = DualQuaterniond::exp(xi);
    // Reference: the screw of half-angle |a| = 1e-4 built from its geometry.
    const double theta = 2e-4 * scale;
    const double slide = 2 * b.dot(axis);
    const Eigen::Vector3d moment = (2 * b - slide * axis) / theta;
    const DualQuaterniond ref = DualQuaterniond::FromScrew({{axis, moment}, theta, slide});
    EXPECT_TRUE(DqNear(q, ref, 1e-12)) << "scale " << scale;  // moment ~ 1e4·eps here
  }
}

TEST(DualQuaternion, ExpOfPureDualIsTranslation) {
  Eigen::Matrix<double, 6, 1> xi;
  xi << 0, 0, 0, 0.1, -0.2, 0.3;
  EXPECT_TRUE(DqNear(DualQuaterniond::exp(xi),
                     DualQuaterniond::FromTranslation(Eigen::Vector3d(0.2, -0.4, 0.6)), 1e-16));
}

TEST(DualQuaternion, PowerSplitsTheScrew) {
  Sampler sampler;
  for (int i = 0; i < 100; ++i) {
    const DualQuaterniond q = sampler.Displacement();
    EXPECT_TRUE(SameDisplacement(q.pow(1.0), q, kTranscendentalTol));
    EXPECT_TRUE(DqNear(q.pow(0.0), DualQuaterniond::Identity(), 1e-15));
    const DualQuaterniond third = q.pow(1.0 / 3.0);
    EXPECT_TRUE(SameDisplacement(third * third * third, q, kTranscendentalTol));
  }
}

TEST(ScLerp, EndPoints) {
  Sampler sampler;
  for (int i = 0; i < 100; ++i) {
    const DualQuaterniond q0 = sampler.Displacement();
    const DualQuaterniond q1 = sampler.Displacement();
    EXPECT_TRUE(DqNear(ScLerp(q0, q1, 0.0), q0, kTranscendentalTol));
    EXPECT_TRUE(SameDisplacement(ScLerp(q0, q1, 1.0), q1, kTranscendentalTol));
  }
}

TEST(ScLerp, ConstantSpeed) {
  Sampler sampler;
  for (int i = 0; i < 100; ++i) {
    const DualQuaterniond q0 = sampler.Displacement();
    const DualQuaterniond q1 = sampler.Displacement();
    // Every quarter step is the same screw displacement (in the moving frame), so the motion
    // has constant angular and linear speed along one screw.
    const DualQuaterniond step = q0.conjugate() * ScLerp(q0, q1, 0.25);
    for (double tau : {0.25, 0.5, 0.75}) {
      const DualQuaterniond next = ScLerp(q0, q1, tau).conjugate() * ScLerp(q0, q1, tau + 0.25);
      EXPECT_TRUE(SameDisplacement(next, step, kTranscendentalTol)) << "tau " << tau;
    }
    // The midpoint, applied twice, gets the whole way.
    const DualQuaterniond half = q0.conjugate() * ScLerp(q0, q1, 0.5);
    EXPECT_TRUE(SameDisplacement(q0 * half * half, q1, kTranscendentalTol));
  }
}

TEST(ScLerp, MidpointOfPureRotationHalvesTheAngle) {
  const DualQuaterniond q1 =
      DualQuaterniond::FromScrew({Line<double>::ThroughPoint({1, 0, 0}, {0, 0, 1}), M_PI / 2, 0.4});
  const Screw<double> half = ScLerp(DualQuaterniond::Identity(), q1, 0.5).toScrew();
  EXPECT_NEAR(half.angle, M_PI / 4, 1e-15);
  EXPECT_NEAR(half.translation, 0.2, 1e-15);
  EXPECT_TRUE(MatrixNear(half.axis.pointClosestToOrigin(), Eigen::Vector3d(1, 0, 0), 1e-14));
}

TEST(RelativeDisplacement, RecoversTheMotionFromTheReference) {
  Sampler sampler;
  for (int i = 0; i < 100; ++i) {
    const DualQuaterniond d0 = sampler.Displacement();
    const DualQuaterniond motion = sampler.Displacement();
    EXPECT_TRUE(DqNear(RelativeDisplacement(motion * d0, d0), motion, kProductTol));
  }
}

}  // namespace
}  // namespace humsynth::synth
