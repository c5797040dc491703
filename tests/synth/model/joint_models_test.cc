#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/model/joint_models.h>

#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using humsynth::testing::DqNear;
using humsynth::testing::MatrixNear;
using humsynth::testing::Sampler;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The closed forms and the hinge products evaluate the same polynomial in sin/cos of half angles
// in a different order: with unit factors and centres within 1 m, they agree to a few tens of eps.
constexpr double kClosedFormTol = 1e-14;

// A rotation by θ about the line through c along g, built from Eigen alone.
Eigen::Isometry3d RotationAboutLine(const Eigen::Vector3d& c, const Eigen::Vector3d& g,
                                    double theta) {
  return Eigen::Translation3d(c) * Eigen::AngleAxisd(theta, g) * Eigen::Translation3d(-c);
}

TEST(RevoluteDisplacement, IsRotationAboutTheAxisLine) {
  Sampler sampler;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d c = sampler.Vector(1.0);
    const Eigen::Vector3d g = sampler.UnitVector();
    const double theta = sampler.Uniform(-2 * M_PI, 2 * M_PI);
    const DualQuaterniond q = RevoluteDisplacement(c, g, theta);
    EXPECT_TRUE(MatrixNear(q.toMatrix4(), RotationAboutLine(c, g, theta).matrix(), 1e-14));
    // Sect. IV-A: the dual scalar is 0 and the dual vector is sin(θ/2)·g⁰ with g⁰ = c × g.
    EXPECT_EQ(q.dual().w(), 0.0);
    EXPECT_TRUE(MatrixNear(q.dual().vec(), std::sin(theta / 2) * c.cross(g), 1e-15));
  }
}

TEST(RevoluteDisplacement, ZeroAngleIsIdentity) {
  EXPECT_TRUE(DqNear(RevoluteDisplacement<double>({1, 2, 3}, {0, 1, 0}, 0.0),
                     DualQuaterniond::Identity(), 0.0));
}

TEST(RotationAboutPoint, LeavesTheCentreInPlace) {
  Sampler sampler;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d c = sampler.Vector(1.0);
    const DualQuaterniond q = RotationAboutPoint(c, sampler.Rotation());
    // Rotating a point of norm ≤ 1.7 m and adding the translation costs a few eps·|c|.
    EXPECT_TRUE(MatrixNear(q.transformPoint(c), c, 1e-14));
    EXPECT_NEAR(q.norm().dual, 0.0, 1e-16);
  }
}

TEST(UniversalDisplacement, ClosedFormEqualsProductOfItsHinges) {
  Sampler sampler;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d c = sampler.Vector(1.0);
    const auto triad = sampler.Triad();
    const double t1 = sampler.Uniform(-M_PI, M_PI);
    const double t2 = sampler.Uniform(-M_PI, M_PI);
    const double angles[2] = {t1, t2};
    const DualQuaterniond product = HingeProduct<double>(c, {triad[0], triad[1]}, angles);
    EXPECT_TRUE(
        DqNear(UniversalDisplacement(c, triad[0], triad[1], t1, t2), product, kClosedFormTol));
  }
}

TEST(SphericalDisplacement, ClosedFormEqualsProductOfItsHinges) {
  Sampler sampler;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d c = sampler.Vector(1.0);
    const auto triad = sampler.Triad();
    const double angles[3] = {sampler.Uniform(-M_PI, M_PI), sampler.Uniform(-M_PI, M_PI),
                              sampler.Uniform(-M_PI, M_PI)};
    const DualQuaterniond product = HingeProduct(c, triad, angles);
    EXPECT_TRUE(DqNear(
        SphericalDisplacement(c, triad[0], triad[1], triad[2], angles[0], angles[1], angles[2]),
        product, kClosedFormTol));
  }
}

TEST(SphericalDisplacement, AlphasNeedARightHandedTriad) {
  // The paper's α1..α4 use g1 × g2 = g3; with g3 flipped the closed form is not the product.
  const Eigen::Vector3d c(0.1, 0.2, 0.3);
  const std::vector<Eigen::Vector3d> left = {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  const double angles[3] = {0.4, 0.5, 0.6};
  const DualQuaterniond closed =
      SphericalDisplacement(c, left[0], left[1], left[2], angles[0], angles[1], angles[2]);
  EXPECT_GT((closed.vector8() - HingeProduct(c, left, angles).vector8()).norm(), 0.1);
}

TEST(SphericalDisplacement, CoversEveryRotationAboutItsCentre) {
  // Three perpendicular hinges reach any orientation: the Euler angles of a random rotation in
  // the triad's frame reproduce it (away from gimbal lock, which the sample avoids).
  Sampler sampler;
  const auto triad = sampler.Triad();
  Eigen::Matrix3d frame;
  frame << triad[0], triad[1], triad[2];
  const Eigen::Vector3d c(0.3, -0.1, 1.2);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaterniond target = sampler.Rotation();
    const Eigen::Matrix3d local = frame.transpose() * target.toRotationMatrix() * frame;
    const Eigen::Vector3d euler = local.eulerAngles(0, 1, 2);  // intrinsic x-y'-z''
    if (std::abs(std::cos(euler[1])) < 0.1) continue;
    const DualQuaterniond q =
        SphericalDisplacement(c, triad[0], triad[1], triad[2], euler[0], euler[1], euler[2]);
    EXPECT_TRUE(humsynth::testing::SameDisplacement(q, RotationAboutPoint(c, target), 1e-13));
  }
}

TEST(JointType, NamesRoundTrip) {
  for (JointType type :
       {JointType::kRevolute, JointType::kUniversal, JointType::kSpherical, JointType::kRigid}) {
    EXPECT_EQ(ParseJointType(JointTypeName(type), "test"), type);
  }
  EXPECT_EQ(DegreesOfFreedom(JointType::kRevolute), 1);
  EXPECT_EQ(DegreesOfFreedom(JointType::kUniversal), 2);
  EXPECT_EQ(DegreesOfFreedom(JointType::kSpherical), 3);
  EXPECT_EQ(DegreesOfFreedom(JointType::kRigid), 0);
}

TEST(JointType, UnknownNameIsInputErrorNamingThePlace) {
  try {
    ParseJointType("ball", "topology.json: joint 'shoulder_l'");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("topology.json: joint 'shoulder_l'"));
    EXPECT_THAT(e.what(), HasSubstr("'ball'"));
  }
}

TEST(Joint, HingeNamesFollowTheDesign) {
  EXPECT_THAT((Joint{"wrist_l", JointType::kRevolute, {}, {{0, 1, 0}}}).HingeNames(),
              ElementsAre("wrist_l"));
  EXPECT_THAT((Joint{"elbow_r", JointType::kUniversal, {}, {}}).HingeNames(),
              ElementsAre("elbow_r_1", "elbow_r_2"));
  EXPECT_THAT((Joint{"neck", JointType::kSpherical, {}, {}}).HingeNames(),
              ElementsAre("neck_1", "neck_2", "neck_3"));
  EXPECT_TRUE((Joint{"lumbar", JointType::kRigid, {}, {}}).HingeNames().empty());
}

TEST(Joint, ValidateRejectsBadAxes) {
  const Eigen::Vector3d x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_NO_THROW((Joint{"ok", JointType::kSpherical, {}, {x, y, z}}).Validate());
  EXPECT_THROW((Joint{"count", JointType::kUniversal, {}, {x}}).Validate(), std::invalid_argument);
  EXPECT_THROW((Joint{"length", JointType::kRevolute, {}, {2 * x}}).Validate(),
               std::invalid_argument);
  EXPECT_THROW((Joint{"skew", JointType::kUniversal, {}, {x, (x + y).normalized()}}).Validate(),
               std::invalid_argument);
  EXPECT_THROW((Joint{"left", JointType::kSpherical, {}, {x, y, -z}}).Validate(),
               std::invalid_argument);
}

TEST(Joint, DisplacementUsesTheClosedForms) {
  Sampler sampler;
  const auto triad = sampler.Triad();
  const Eigen::Vector3d c = sampler.Vector(1.0);
  const double angles[3] = {0.3, -1.1, 2.0};
  EXPECT_TRUE(DqNear((Joint{"s", JointType::kSpherical, c, triad}).Displacement(angles),
                     HingeProduct(c, triad, angles), kClosedFormTol));
  EXPECT_TRUE(
      DqNear((Joint{"t", JointType::kUniversal, c, {triad[2], triad[0]}}).Displacement(angles),
             HingeProduct<double>(c, {triad[2], triad[0]}, angles), kClosedFormTol));
  EXPECT_TRUE(DqNear((Joint{"r", JointType::kRevolute, c, {triad[1]}}).Displacement(angles),
                     RevoluteDisplacement(c, triad[1], angles[0]), 0.0));
  EXPECT_TRUE(DqNear((Joint{"fixed", JointType::kRigid, c, {}}).Displacement(angles),
                     DualQuaterniond::Identity(), 0.0));
}

// An S-T-R chain with random geometry.
Chain RandomArm(Sampler& sampler) {
  const auto s = sampler.Triad();
  const auto t = sampler.Triad();
  return Chain{"arm",
               {{"shoulder", JointType::kSpherical, sampler.Vector(1.0), s},
                {"elbow", JointType::kUniversal, sampler.Vector(1.0), {t[0], t[1]}},
                {"wrist", JointType::kRevolute, sampler.Vector(1.0), {sampler.UnitVector()}}}};
}

TEST(LinkDisplacements, IsTheProductAlongTheChain) {
  // Eq. (6): Q_arm = Ĝ·Ŝ·T̂·R̂, each prefix moving one link.
  Sampler sampler;
  for (int i = 0; i < 50; ++i) {
    const Chain arm = RandomArm(sampler);
    const DualQuaterniond base = sampler.Displacement();
    std::vector<double> angles(6);
    for (double& a : angles) a = sampler.Uniform(-M_PI, M_PI);
    const auto links = LinkDisplacements(arm, base, angles);
    ASSERT_EQ(links.size(), 3u);
    const DualQuaterniond s = arm.joints[0].Displacement(&angles[0]);
    const DualQuaterniond t = arm.joints[1].Displacement(&angles[3]);
    const DualQuaterniond r = arm.joints[2].Displacement(&angles[5]);
    EXPECT_TRUE(DqNear(links[0], base * s, 1e-13));
    EXPECT_TRUE(DqNear(links[1], base * s * t, 1e-13));
    EXPECT_TRUE(DqNear(links[2], base * s * t * r, 1e-13));
  }
}

TEST(LinkDisplacements, MatchesBodyFramesComposedLocally) {
  // The same chain built as a robotics tree would be: each body frame sits at its joint centre,
  // world-aligned at the reference, and turns about its hinges in its own (moving) frame. The
  // product of exponentials in the fixed frame (Eq. (3)) must give the same link poses.
  Sampler sampler;
  for (int i = 0; i < 50; ++i) {
    const Chain arm = RandomArm(sampler);
    std::vector<double> angles(6);
    for (double& a : angles) a = sampler.Uniform(-M_PI, M_PI);
    const auto links = LinkDisplacements(arm, DualQuaterniond::Identity(), angles);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Eigen::Vector3d parent_origin = Eigen::Vector3d::Zero();
    std::size_t next = 0;
    for (std::size_t k = 0; k < arm.joints.size(); ++k) {
      const Joint& joint = arm.joints[k];
      pose = pose * Eigen::Translation3d(joint.center - parent_origin);
      for (const Eigen::Vector3d& axis : joint.axes) {
        pose = pose * Eigen::AngleAxisd(angles[next++], axis);
      }
      parent_origin = joint.center;
      const Eigen::Isometry3d expected = links[k].toIsometry() * Eigen::Translation3d(joint.center);
      EXPECT_TRUE(MatrixNear(pose.matrix(), expected.matrix(), 1e-13)) << "link " << k;
    }
  }
}

TEST(LinkDisplacements, ZeroAnglesGiveTheBase) {
  Sampler sampler;
  const Chain arm = RandomArm(sampler);
  const DualQuaterniond base = sampler.Displacement();
  for (const auto& link : LinkDisplacements(arm, base, std::vector<double>(6, 0.0))) {
    EXPECT_TRUE(DqNear(link, base, 1e-15));
  }
}

TEST(LinkDisplacements, WrongAngleCountThrows) {
  Sampler sampler;
  const Chain arm = RandomArm(sampler);
  EXPECT_EQ(arm.Dof(), 6);
  EXPECT_THROW(LinkDisplacements(arm, DualQuaterniond::Identity(), std::vector<double>(5)),
               std::invalid_argument);
}

}  // namespace
}  // namespace humsynth::synth
