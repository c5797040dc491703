#include <gtest/gtest.h>
#include <humsynth/synth/model/skeleton_kinematics.h>
#include <humsynth/synth/synthetic/performer.h>

#include <cmath>
#include <random>
#include <string>

#include "support/test_support.h"
#include "synthesis/internal/marker_residual.h"

namespace humsynth::synth {
namespace {

using internal::JointBlockSize;
using internal::RefinementModel;
using internal::SegmentMarkersResidual;

Skeleton TrueSkeleton() {
  PerformerOptions options;
  options.frames = 10;
  return GeneratePerformer(options).truth;
}

// One marker's unknowns at a random point: every angle, turn and offset of a size where each term
// of the derivatives matters (angles up to 1.5 rad, axis turns and root turn of 0.2–0.5 rad).
struct Point {
  std::vector<double> root;     // ω, t
  std::vector<double> angles;   // every hinge, trajectory order
  std::vector<double> limb;     // the segment's limb's, in its block's order
  std::vector<double> markers;  // the segment's three markers
  std::vector<std::vector<double>> joints;
};

void PackLimb(const RefinementModel& model, int segment, Point& p) {
  p.limb.clear();
  if (model.LimbOf(segment) < 0) return;
  for (int h : model.LimbHinges(model.LimbOf(segment))) p.limb.push_back(p.angles[h]);
}

Point RandomPoint(const RefinementModel& model, const Skeleton& skeleton, int segment,
                  testing::Sampler& sampler) {
  Point p;
  const Eigen::Vector3d omega = 0.5 * sampler.UnitVector();
  const Eigen::Vector3d t = sampler.Vector(1.0);
  p.root = {omega.x(), omega.y(), omega.z(), t.x(), t.y(), t.z()};
  for (int h = 0; h < model.HingeCount(); ++h) p.angles.push_back(sampler.Uniform(-1.5, 1.5));
  PackLimb(model, segment, p);
  for (int m = 0; m < 3; ++m) {
    const Eigen::Vector3d marker = skeleton.joints.back().center + sampler.Vector(0.3);
    p.markers.insert(p.markers.end(), marker.data(), marker.data() + 3);
  }
  for (int j : model.Chain(segment)) {
    const RefinementModel::Link& link = model.link(j);
    std::vector<double> block(JointBlockSize(link.type));
    const Eigen::Vector3d c = link.centre + sampler.Vector(0.02);
    for (int k = 0; k < 3; ++k) block[k] = c[k];
    if (block.size() == 6) {
      const Eigen::Vector3d phi = 0.2 * sampler.UnitVector();
      for (int k = 0; k < 3; ++k) block[3 + k] = phi[k];
    }
    p.joints.push_back(block);
  }
  return p;
}

std::vector<double*> Blocks(Point& p) {
  std::vector<double*> blocks{p.root.data()};
  if (!p.limb.empty()) blocks.push_back(p.limb.data());
  blocks.push_back(p.markers.data());
  for (std::vector<double>& b : p.joints) blocks.push_back(b.data());
  return blocks;
}

TEST(RefinementModel, LimbsAreTheHingesBelowTheRootsSegments) {
  const Skeleton skeleton = TrueSkeleton();
  const RefinementModel model(skeleton);
  // The paper's topology with a rigid lumbar: the neck, each arm and each leg.
  ASSERT_EQ(model.LimbCount(), 5);
  int hinges = 0;
  for (int l = 0; l < model.LimbCount(); ++l) hinges += model.LimbHinges(l).size();
  EXPECT_EQ(hinges, skeleton.Dof());
  EXPECT_EQ(model.LimbOf(model.SegmentIndex("pelvis")), -1);
  EXPECT_EQ(model.LimbOf(model.SegmentIndex("thorax")), -1);
  EXPECT_EQ(model.LimbHinges(model.LimbOf(model.SegmentIndex("head"))).size(), 3u);
  EXPECT_EQ(model.LimbOf(model.SegmentIndex("hand_l")),
            model.LimbOf(model.SegmentIndex("upper_arm_l")));
  EXPECT_EQ(model.LimbHinges(model.LimbOf(model.SegmentIndex("foot_r"))).size(), 6u);
  EXPECT_EQ(model.Chain(model.SegmentIndex("foot_r")).size(), 3u);
}

TEST(SegmentMarkersResidual, IsTheSkeletonsForwardKinematicsAtTheStart) {
  const Skeleton skeleton = TrueSkeleton();
  const RefinementModel model(skeleton);
  const SkeletonKinematics kinematics(skeleton);
  testing::Sampler sampler(3);
  for (const char* name : {"hand_l", "foot_r", "head", "thorax", "pelvis"}) {
    SCOPED_TRACE(name);
    const int segment = model.SegmentIndex(name);
    ASSERT_GE(segment, 0);
    Point p = RandomPoint(model, skeleton, segment, sampler);
    // The start structure, the root's turn all in R0.
    for (std::size_t i = 0; i < p.joints.size(); ++i) {
      const RefinementModel::Link& link = model.link(model.Chain(segment)[i]);
      std::fill(p.joints[i].begin(), p.joints[i].end(), 0.0);
      for (int k = 0; k < 3; ++k) p.joints[i][k] = link.centre[k];
    }
    RigidMotion root;
    root.rotation = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, -1, 2).normalized()).matrix();
    root.translation = Eigen::Vector3d(p.root[3], p.root[4], p.root[5]);
    for (int k = 0; k < 3; ++k) p.root[k] = 0.0;
    KinematicState state;
    kinematics.Pose(root, p.angles.data(), state);
    // The third and second markers seen, plain distances from the origin: the model's markers.
    const SegmentMarkersResidual residual(
        model, segment, 3, root.rotation,
        {{2, Eigen::Vector3d::Zero()}, {1, Eigen::Vector3d::Zero()}}, 0.0);
    Eigen::Matrix<double, 6, 1> r;
    ASSERT_EQ(residual.num_residuals(), 6);
    ASSERT_TRUE(residual.Evaluate(Blocks(p).data(), r.data(), nullptr));
    for (int seen = 0; seen < 2; ++seen) {
      const int slot = 2 - seen;
      const Eigen::Vector3d marker(p.markers[3 * slot], p.markers[3 * slot + 1],
                                   p.markers[3 * slot + 2]);
      const Eigen::Vector3d expected = state.segments[kinematics.SegmentIndex(name)](marker);
      // Two double-precision compositions of at most six rotations: 1e-12 m.
      EXPECT_LE((r.segment<3>(3 * seen) - expected).norm(), 1e-12);
    }
  }
}

TEST(SegmentMarkersResidual, JacobiansMatchCentralDifferences) {
  const Skeleton skeleton = TrueSkeleton();
  const RefinementModel model(skeleton);
  testing::Sampler sampler(5);
  const Eigen::Matrix3d root_start =
      Eigen::AngleAxisd(-0.6, Eigen::Vector3d(0.3, 1, 0.2).normalized()).matrix();
  for (double scale : {0.0, 0.02}) {
    for (const char* name : {"hand_l", "hand_r", "foot_l", "foot_r", "head", "thorax"}) {
      SCOPED_TRACE(std::string(name) + " scale " + std::to_string(scale));
      const int segment = model.SegmentIndex(name);
      Point p = RandomPoint(model, skeleton, segment, sampler);
      std::vector<double*> blocks = Blocks(p);
      // Captured where the loss is near its quadratic start (1 cm from the model's marker) and
      // far out on its tail (0.5 m): both branches of the robust factor.
      const SegmentMarkersResidual plain(
          model, segment, 3, root_start,
          {{0, Eigen::Vector3d::Zero()}, {2, Eigen::Vector3d::Zero()}}, 0.0);
      Eigen::Matrix<double, 6, 1> at;
      plain.Evaluate(blocks.data(), at.data(), nullptr);
      const SegmentMarkersResidual residual(model, segment, 3, root_start,
                                            {{0, at.head<3>() + 0.01 * sampler.UnitVector()},
                                             {2, at.tail<3>() + 0.5 * sampler.UnitVector()}},
                                            scale);
      const std::vector<int32_t>& sizes = residual.parameter_block_sizes();
      ASSERT_EQ(sizes.size(), blocks.size());
      const int rows = residual.num_residuals();
      std::vector<std::vector<double>> jacobians(sizes.size());
      std::vector<double*> pointers;
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        jacobians[b].assign(rows * sizes[b], 0.0);
        pointers.push_back(jacobians[b].data());
      }
      Eigen::VectorXd r(rows);
      ASSERT_TRUE(residual.Evaluate(blocks.data(), r.data(), pointers.data()));
      // Central differences: truncation h²/6·|r'''| ≈ 1e-13 on metre lengths and radian angles,
      // rounding ε·|r|/h ≈ 1e-10 for h = 1e-6; 1e-8 is well above both and far below any
      // derivative term (each is O(0.01–1)).
      const double h = 1e-6;
      for (std::size_t b = 0; b < sizes.size(); ++b) {
        for (int c = 0; c < sizes[b]; ++c) {
          const double keep = blocks[b][c];
          Eigen::VectorXd plus(rows), minus(rows);
          blocks[b][c] = keep + h;
          residual.Evaluate(blocks.data(), plus.data(), nullptr);
          blocks[b][c] = keep - h;
          residual.Evaluate(blocks.data(), minus.data(), nullptr);
          blocks[b][c] = keep;
          const Eigen::VectorXd numeric = (plus - minus) / (2 * h);
          Eigen::VectorXd analytic(rows);
          for (int row = 0; row < rows; ++row) analytic[row] = jacobians[b][row * sizes[b] + c];
          EXPECT_LE((numeric - analytic).norm(), 1e-8) << "block " << b << " column " << c;
        }
      }
    }
  }
}

TEST(CauchyRootScale, CarriesTheCauchyLossAndItsDerivative) {
  const double a = 0.02;
  // Either side of the series' end (u = s/a² = 1e-4, s = 4e-8), and far out on the tail.
  for (double s : {0.0, 1e-14, 1e-9, 3.9e-8, 4.1e-8, 1e-6, 4e-4, 0.25}) {
    SCOPED_TRACE(s);
    double dg;
    const double g = internal::CauchyRootScale(s, a, &dg);
    // ½|g·r|² = ½ρ(s), ρ(s) = a²·log(1 + s/a²); relative 1e-12 is double precision after a log.
    EXPECT_NEAR(g * g * s, a * a * std::log1p(s / (a * a)), 1e-12 * s);
    // g' against a central difference of relative step 1e-4 (truncation ~1e-8 relative) where
    // g itself changes by far more than its rounding; near 0, against its limit −1/(4a²)
    // (g ≈ 1 − s/(4a²)), which it meets to O(s/a²) ≤ 3e-6 relative there.
    if (s < 1e-9) {
      EXPECT_NEAR(dg, -1 / (4 * a * a), 1e-5 / (4 * a * a));
    } else {
      double unused;
      const double numeric = (internal::CauchyRootScale(s * (1 + 1e-4), a, &unused) -
                              internal::CauchyRootScale(s * (1 - 1e-4), a, &unused)) /
                             (2e-4 * s);
      EXPECT_NEAR(dg, numeric, 1e-6 * std::abs(numeric) + 1e-9);
    }
  }
  double dg;
  EXPECT_EQ(internal::CauchyRootScale(0.3, 0.0, &dg), 1.0);
  EXPECT_EQ(dg, 0.0);
}

TEST(SelectRefinementFrames, SpreadsOverTheFramesThatSeeMostMarkers) {
  // One hinge sweeping 0..1 rad over 101 frames; frames 40–59 see only half the markers.
  const int n = 101;
  std::vector<int> visible(n, 60);
  std::vector<bool> usable(n, true);
  std::vector<double> angles(n);
  for (int f = 0; f < n; ++f) angles[f] = f / 100.0;
  for (int f = 40; f < 60; ++f) visible[f] = 30;
  usable[100] = false;
  const std::vector<int> chosen = internal::SelectRefinementFrames(visible, usable, angles, 1, 5);
  ASSERT_EQ(chosen.size(), 5u);
  for (int f : chosen) {
    EXPECT_TRUE(f < 40 || f >= 60) << f;
    EXPECT_LT(f, 100);
  }
  // The ends of the sweep are the farthest apart, so both are in.
  EXPECT_EQ(chosen.front(), 0);
  EXPECT_EQ(chosen.back(), 99);
  // More frames asked for than qualify: the ones seeing the most, half-hidden ones included.
  EXPECT_EQ(internal::SelectRefinementFrames(visible, usable, angles, 1, 200).size(), 100u);
}

}  // namespace
}  // namespace humsynth::synth
