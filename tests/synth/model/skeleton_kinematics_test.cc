#include <gtest/gtest.h>
#include <humsynth/synth/model/skeleton_kinematics.h>
#include <humsynth/synth/synthetic/performer.h>

#include <map>
#include <random>

namespace humsynth::synth {
namespace {

// Angles in a few radians' range, so every hinge term of the closed forms matters.
std::vector<double> RandomAngles(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  std::vector<double> out(n);
  for (double& a : out) a = angle(rng);
  return out;
}

Skeleton TrueSkeleton() {
  PerformerOptions options;
  options.frames = 10;
  return GeneratePerformer(options).truth;
}

TEST(SkeletonKinematics, SegmentPosesMatchTheDualQuaternionChains) {
  const Skeleton skeleton = TrueSkeleton();
  const SkeletonKinematics kinematics(skeleton);
  ASSERT_EQ(kinematics.HingeCount(), skeleton.Dof());
  std::mt19937 rng(7);
  const std::vector<double> angles = RandomAngles(skeleton.Dof(), rng);
  const DualQuaterniond root = DualQuaterniond::FromRotationTranslation(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(0.3, -1.2, 0.9));
  KinematicState state;
  kinematics.Pose(RigidMotion::From(root), angles.data(), state);
  // The paper's Eq. (3) and (6) with its closed forms Ĵ(θ), composed independently here.
  std::map<std::string, DualQuaterniond> expected{{skeleton.segments.front().name, root}};
  int column = 0;
  for (const SkeletonJoint& joint : skeleton.joints) {
    expected[joint.child] =
        expected.at(joint.parent) * joint.joint().Displacement(angles.data() + column);
    column += joint.joint().Dof();
  }
  const Eigen::Vector3d probe(0.1, 0.2, 1.0);  // a point a body's size from the origin
  for (const auto& [segment, q] : expected) {
    const int s = kinematics.SegmentIndex(segment);
    ASSERT_GE(s, 0) << segment;
    // Both are double-precision compositions of at most six rotations: 1e-12 m.
    EXPECT_LE((state.segments[s](probe) - q.transformPoint(probe)).norm(), 1e-12) << segment;
  }
}

TEST(SkeletonKinematics, PointJacobianMatchesFiniteDifferences) {
  const Skeleton skeleton = TrueSkeleton();
  const SkeletonKinematics kinematics(skeleton);
  std::mt19937 rng(11);
  std::vector<double> angles = RandomAngles(kinematics.HingeCount(), rng);
  const RigidMotion root = RigidMotion::From(DualQuaterniond::FromRotationTranslation(
      Eigen::Quaterniond(Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(1, 2, 0.1)));
  const int hand = kinematics.SegmentIndex("hand_l");
  ASSERT_GE(hand, 0);
  const Eigen::Vector3d marker_ref(0.5, 0.6, 1.2);
  const Eigen::Vector3d pivot(0.9, 2.1, 1.0);
  KinematicState state;
  kinematics.Pose(root, angles.data(), state);
  const Eigen::Vector3d p = state.segments[hand](marker_ref);
  Eigen::MatrixXd jacobian(3, 6 + kinematics.HingeCount());
  kinematics.PointJacobian(state, hand, p, pivot, jacobian);

  // Central differences: error O(h²) ≈ 1e-10 for h = 1e-5 on unit-scale curvature.
  const double h = 1e-5;
  auto moved = [&](const RigidMotion& r, const std::vector<double>& a) {
    KinematicState s;
    kinematics.Pose(r, a.data(), s);
    return s.segments[hand](marker_ref);
  };
  for (int c = 0; c < 6; ++c) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step[c % 3] = h;
    const bool rotate = c >= 3;
    const RigidMotion plus = SkeletonKinematics::StepRoot(
        root, rotate ? Eigen::Vector3d::Zero() : step, rotate ? step : Eigen::Vector3d::Zero(),
        pivot);
    const RigidMotion minus = SkeletonKinematics::StepRoot(
        root, rotate ? Eigen::Vector3d::Zero() : Eigen::Vector3d(-step),
        rotate ? Eigen::Vector3d(-step) : Eigen::Vector3d::Zero(), pivot);
    const Eigen::Vector3d numeric = (moved(plus, angles) - moved(minus, angles)) / (2 * h);
    EXPECT_LE((numeric - jacobian.col(c)).norm(), 1e-8) << "root column " << c;
  }
  const std::vector<int>& moving = kinematics.HingesMoving(hand);
  for (int k = 0; k < kinematics.HingeCount(); ++k) {
    std::vector<double> a = angles, b = angles;
    a[k] += h;
    b[k] -= h;
    const Eigen::Vector3d numeric = (moved(root, a) - moved(root, b)) / (2 * h);
    EXPECT_LE((numeric - jacobian.col(6 + k)).norm(), 1e-8) << "hinge " << k;
    const bool moves = std::find(moving.begin(), moving.end(), k) != moving.end();
    EXPECT_EQ(moves, numeric.norm() > 1e-6) << "hinge " << k;
  }
}

TEST(SkeletonKinematics, RootPoseRoundTripsThroughTheDisplacement) {
  const Skeleton skeleton = TrueSkeleton();
  const SkeletonKinematics kinematics(skeleton);
  const DualQuaterniond pose = DualQuaterniond::FromRotationTranslation(
      Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitY())),
      Eigen::Vector3d(-0.2, 0.4, 0.95));
  const DualQuaterniond back = kinematics.RootPose(kinematics.RootDisplacement(pose));
  const Eigen::Vector3d probe(0.3, 0.1, 1.0);
  EXPECT_LE((back.transformPoint(probe) - pose.transformPoint(probe)).norm(), 1e-12);
}

}  // namespace
}  // namespace humsynth::synth
