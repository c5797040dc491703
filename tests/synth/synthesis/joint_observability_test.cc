#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/model/topology.h>
#include <humsynth/synth/synthesis/joint_observability.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>

#include <algorithm>
#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kDeg = M_PI / 180.0;

JointSolution Solve(const std::string& name, JointType type, const JointMotion& motion) {
  return SolveJoint(name, type, motion, EstimateJoint(name, type, motion));
}

JointSolution Solve(const SkeletonJoint& truth, const SegmentFrames& frames) {
  return Solve(truth.name, truth.type, RelativeJointMotion(frames, truth.parent, truth.child));
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string all;
  for (const std::string& l : lines) all += l + "\n";
  return all;
}

bool Finite(const JointUncertainty& u) {
  bool ok = std::isfinite(u.centre_m) && u.centre_direction.allFinite() && std::isfinite(u.line_m);
  for (double a : u.axes_rad) ok = ok && std::isfinite(a);
  return ok;
}

constexpr char kRevoluteCentre[] =
    "the centre along the hinge axis is never observable: the point reported is the one nearest "
    "the segments' midpoint";

TEST(JointUncertainty, NoiseFreeRangeOfMotionIsCertainAndSaysOnlyTheRevoluteCentre) {
  // Exact segment frames: the residuals are the solver's convergence (cost ~1e-20), so every σ is
  // below a micrometre / microradian by many orders; 1e-6 leaves room for a looser convergence.
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 400;
  const Performer p = GeneratePerformer(options);
  for (const SkeletonJoint& truth : p.truth.joints) {
    if (truth.type == JointType::kRigid) continue;
    SCOPED_TRACE(truth.name);
    const JointSolution s = Solve(truth, p.true_segments);
    const JointUncertainty& u = s.uncertainty;
    EXPECT_TRUE(Finite(u));
    EXPECT_LE(u.centre_m, 1e-6);
    EXPECT_LE(u.line_m, 1e-6);
    EXPECT_EQ(u.axes_rad.size(), truth.type == JointType::kSpherical ? 0u : truth.axes.size());
    for (double a : u.axes_rad) EXPECT_LE(a, 1e-6);
    EXPECT_EQ(u.undetermined_directions, 0);
    const std::vector<std::string> said = ObservabilityStatements(s);
    if (truth.type == JointType::kRevolute) {
      EXPECT_THAT(said, ::testing::ElementsAre(kRevoluteCentre));
    } else {
      EXPECT_THAT(said, ::testing::IsEmpty());
    }
  }
}

TEST(JointUncertainty, SkeletonCarriesTheNumbersAndStatements) {
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 200;
  SynthesisOptions paper;
  paper.topology = PaperTopology();
  const SynthesisResult r = SynthesizeSkeleton(GeneratePerformer(options).true_segments, paper);
  EXPECT_FALSE(r.skeleton.find("lumbar")->uncertainty.has_value());  // rigid: nothing to fit
  ASSERT_TRUE(r.skeleton.find("knee_l")->uncertainty.has_value());
  EXPECT_EQ(r.skeleton.find("knee_l")->uncertainty->axes_rad.size(), 2u);
  EXPECT_THAT(r.skeleton.find("wrist_l")->observability, ::testing::Contains(kRevoluteCentre));
}

TEST(JointUncertainty, RigidLumbarThatMovesSaysHowToLetItMove) {
  // The generated performer's trunk is rigid: in the paper's topology its lumbar says nothing.
  // Twist the thorax by up to 12° about the vertical (8.5° rms, a trunk in gait) and the rigid
  // lumbar says so, by name, with the topology that frees it; the statement's threshold is 3° rms.
  PerformerOptions options;
  options.motion = PerformerMotion::kWalk;
  options.frames = 240;
  SegmentFrames frames = GeneratePerformer(options).true_segments;
  const auto lumbar_says = [](const SegmentFrames& f) {
    SynthesisOptions paper;
    paper.topology = PaperTopology();
    return Joined(SynthesizeSkeleton(f, paper).skeleton.find("lumbar")->observability);
  };
  EXPECT_EQ(lumbar_says(frames), "");
  SegmentTrack& thorax = *std::find_if(frames.segments.begin(), frames.segments.end(),
                                       [](const SegmentTrack& t) { return t.name == "thorax"; });
  for (std::size_t i = 0; i < thorax.pose.size(); ++i) {
    const double angle = 12.0 * kDeg * std::sin(2.0 * M_PI * static_cast<double>(i) / 120.0);
    const Eigen::Vector3d origin = thorax.pose[i].translation();
    const DualQuaterniond twist =
        DualQuaterniond::FromTranslation(origin) *
        DualQuaterniond::FromRotationTranslation(
            Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())),
            Eigen::Vector3d::Zero()) *
        DualQuaterniond::FromTranslation(-origin);
    thorax.pose[i] = twist * thorax.pose[i];
  }
  const std::string said = lumbar_says(frames);
  EXPECT_THAT(said, HasSubstr("rigid, yet its segments turn 8."));
  EXPECT_THAT(said, HasSubstr("\"lumbar\": \"S\""));
}

TEST(JointUncertainty, SecondHingeThatBarelyMovesIsCalledOut) {
  // A walk whose samples are cut to those where knee_l_2 (the knee's axial rotation) stays within
  // ±1.5°: its axis and the T centre are then what the statements say.
  PerformerOptions options;
  options.motion = PerformerMotion::kWalk;
  options.frames = 600;
  const Performer p = GeneratePerformer(options);
  const SkeletonJoint& knee = *p.truth.find("knee_l");
  const JointMotion full = RelativeJointMotion(p.true_segments, knee.parent, knee.child);
  const auto& hinges = p.truth_trajectory.hinges;
  const int column =
      static_cast<int>(std::find(hinges.begin(), hinges.end(), "knee_l_2") - hinges.begin());
  JointMotion cut = full;
  cut.frames.clear();
  cut.relative.clear();
  for (std::size_t i = 0; i < full.frames.size(); ++i) {
    if (std::abs(p.truth_trajectory.Angle(full.frames[i], column)) > 1.5 * kDeg) continue;
    cut.frames.push_back(full.frames[i]);
    cut.relative.push_back(full.relative[i]);
  }
  ASSERT_GE(cut.frames.size(), 50u);
  const JointSolution s = Solve("knee_l", JointType::kUniversal, cut);
  EXPECT_TRUE(Finite(s.uncertainty));
  const std::string said = Joined(ObservabilityStatements(s));
  EXPECT_THAT(said, HasSubstr("hinge knee_l_2 moved only "));
  EXPECT_THAT(said, HasSubstr("its axis is not determined by this motion"));
  EXPECT_THAT(said, HasSubstr("the T centre needs rotation about both axes; knee_l_2 turned only"));
  EXPECT_THAT(said, Not(HasSubstr("knee_l_1")));  // the flexion hinge moved plenty
  EXPECT_THAT(said, Not(HasSubstr("barely moved")));
}

TEST(JointUncertainty, MotionlessJointSaysItDeterminesNothingWithoutNanOrInf) {
  // No motion at all: every structure direction is a gauge (JᵀJ = 0), the pseudo-inverse drops
  // them all, and what is left is finite.
  JointMotion motion;
  motion.parent_origin = Eigen::Vector3d(0, 0, 1);
  motion.child_origin = Eigen::Vector3d(0, 0, 0.6);
  for (int i = 0; i < 50; ++i) {
    motion.frames.push_back(i);
    motion.relative.push_back(DualQuaterniond::Identity());
  }
  for (const JointType type :
       {JointType::kRevolute, JointType::kUniversal, JointType::kSpherical}) {
    SCOPED_TRACE(std::string(JointTypeName(type)));
    const JointSolution s = Solve("knee_l", type, motion);
    EXPECT_TRUE(Finite(s.uncertainty));
    EXPECT_GT(s.uncertainty.undetermined_directions, 0);
    const std::string said = Joined(ObservabilityStatements(s));
    EXPECT_THAT(said, HasSubstr("barely moved: knee_l turned at most 0.0°"));
    EXPECT_THAT(said, HasSubstr("not determined at all"));
  }
}

TEST(JointUncertainty, RevoluteGaugeStaysFiniteOnNoisyData) {
  // The R line's slide along its axis is no parameter (steps across the line only), so noisy data
  // give a finite σ for the line and its direction.
  PerformerOptions options;
  options.motion = PerformerMotion::kRom;
  options.frames = 300;
  options.noise_mm = 1.0;
  const Performer p = GeneratePerformer(options);
  const SegmentFrames frames = FitSegmentFrames(p.markers, p.marker_set);
  for (const char* name : {"wrist_l", "ankle_r"}) {
    const JointSolution s = Solve(*p.truth.find(name), frames);
    EXPECT_TRUE(Finite(s.uncertainty)) << name;
    EXPECT_GT(s.uncertainty.line_m, 0.0) << name;
    EXPECT_EQ(s.uncertainty.undetermined_directions, 0) << name;
  }
}

TEST(JointUncertainty, NoisyCentreSigmaMatchesTheActualError) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // 1 mm marker noise, 4 seeds, all 13 moving joints (S and T centres, R axis lines across the
  // axis). If the reported covariance were exact, the error e is Gaussian with principal σ's
  // σ1 ≥ σ2 ≥ σ3 and σ1 reported, so E|e|²/σ1² = 1 + (σ2² + σ3²)/σ1² lies in [1, 3]: the rms of
  // |e|/σ1 over the cases should lie in [1, √3]. The noise model behind σ (isotropic per-segment
  // pose noise, linearised) is approximate, so allow a factor 2 either way: [0.5, 3.5]. Per case,
  // |e| > 4·σ1 has probability below P(χ²₃ > 16) ≈ 0.1 %, so a case beyond that is a wrong σ.
  double sum_ratio_squares = 0.0;
  int cases = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    PerformerOptions options;
    options.motion = PerformerMotion::kRom;
    options.frames = 1200;
    options.noise_mm = 1.0;
    options.seed = seed;
    const Performer p = GeneratePerformer(options);
    const SegmentFrames frames = FitSegmentFrames(p.markers, p.marker_set);
    for (const SkeletonJoint& truth : p.truth.joints) {
      if (truth.type == JointType::kRigid) continue;
      SCOPED_TRACE(truth.name + " seed " + std::to_string(seed));
      const JointSolution s = Solve(truth, frames);
      const bool revolute = truth.type == JointType::kRevolute;
      const double error = revolute ? (s.joint.center - truth.center).cross(s.joint.axes[0]).norm()
                                    : (s.joint.center - truth.center).norm();
      const double sigma = revolute ? s.uncertainty.line_m : s.uncertainty.centre_m;
      ASSERT_GT(sigma, 0.0);
      EXPECT_LT(error, 4 * sigma) << "error " << error << " σ " << sigma;
      sum_ratio_squares += (error / sigma) * (error / sigma);
      ++cases;
    }
  }
  const double rms_ratio = std::sqrt(sum_ratio_squares / cases);
  EXPECT_GT(rms_ratio, 0.5);
  EXPECT_LT(rms_ratio, 3.5);
}

TEST(ObservabilityStatements, SayTheNumbersInPlainWords) {
  JointSolution s;
  s.joint = Joint{"shoulder_l",
                  JointType::kSpherical,
                  Eigen::Vector3d::Zero(),
                  {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}};
  s.ranges = {{"shoulder_l_1", -0.5, 0.5}, {"shoulder_l_2", -0.2, 0.3}, {"shoulder_l_3", 0, 1}};
  s.gimbal_margin_rad = 4.0 * kDeg;
  s.uncertainty.centre_m = 8e-3;
  s.uncertainty.centre_direction = Eigen::Vector3d::UnitZ();
  EXPECT_THAT(ObservabilityStatements(s),
              ::testing::ElementsAre("centre uncertain by ±8.0 mm along (0.00, 0.00, 1.00)",
                                     "the S decomposition came within 4.0° of gimbal lock"));

  JointSolution r;
  r.joint =
      Joint{"wrist_l", JointType::kRevolute, Eigen::Vector3d::Zero(), {Eigen::Vector3d::UnitX()}};
  r.ranges = {{"wrist_l", -1.2 * kDeg, 1.9 * kDeg}};
  r.uncertainty.axes_rad = {7.0 * kDeg};
  EXPECT_THAT(ObservabilityStatements(r),
              ::testing::ElementsAre(kRevoluteCentre,
                                     "hinge wrist_l moved only 3.1° (from -1.2° to 1.9°): its "
                                     "axis is not determined by this motion",
                                     "axis of wrist_l uncertain by ±7.0°"));
}

}  // namespace
}  // namespace humsynth::synth
