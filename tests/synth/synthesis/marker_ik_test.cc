#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/synthesis/marker_ik.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>

#include <cmath>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

using ::testing::HasSubstr;

struct Fitted {
  Performer performer;
  SegmentFrames frames;
  SynthesisResult synthesis;
};

Fitted Synthesize(PerformerMotion motion, int frames, double noise_mm, double gaps = 0.0) {
  PerformerOptions options;
  options.motion = motion;
  options.frames = frames;
  options.noise_mm = noise_mm;
  options.gaps = gaps;
  Fitted out{GeneratePerformer(options), {}, {}};
  out.frames = FitSegmentFrames(out.performer.markers, out.performer.marker_set);
  SynthesisOptions synthesis;
  synthesis.angles = AngleSource::kSegments;  // the segment-frame trajectory: the fit's start
  out.synthesis = SynthesizeSkeleton(out.frames, synthesis);
  return out;
}

double Max(const std::vector<double>& values) {
  double worst = 0.0;
  for (double v : values) worst = std::isnan(v) ? worst : std::max(worst, v);
  return worst;
}

TEST(SolveMarkerIk, NoiseFreeFitReproducesEveryMarker) {
  const Fitted f = Synthesize(PerformerMotion::kRom, 240, 0.0);
  const MarkerIkResult r =
      SolveMarkerIk(f.synthesis.skeleton, f.frames.markers, f.synthesis.trajectory);
  ASSERT_EQ(r.trajectory.FrameCount(), 240);
  // Noise-free, the synthesized model carries every marker exactly (PlaceMarkers' test: < 1 µm),
  // so the fit's residual is the solver's tolerance: 0.01 mm is the bound the marker error has.
  EXPECT_LE(Max(r.rms_m), 1e-5);
  EXPECT_EQ(r.held_frames, 0);
  EXPECT_THAT(r.rejected, ::testing::Each(0));
}

TEST(SolveMarkerIk, FindsThePoseFromADistantStart) {
  const Fitted f = Synthesize(PerformerMotion::kWalk, 60, 0.0);
  Trajectory start = f.synthesis.trajectory;
  // Half a radian off on every hinge and 5 cm off at the root: far outside one frame's motion.
  for (double& a : start.angles) a += 0.5;
  for (DualQuaterniond& root : start.root) {
    root = DualQuaterniond::FromTranslation(Eigen::Vector3d(0.05, 0, 0)) * root;
  }
  MarkerIkOptions options;
  options.range_margin_rad = 10.0;  // the shifted start lies outside the observed ranges
  const MarkerIkResult r = SolveMarkerIk(f.synthesis.skeleton, f.frames.markers, start, options);
  EXPECT_LE(Max(r.rms_m), 1e-5);  // as above: noise-free, the fit is exact
}

TEST(SolveMarkerIk, JumpingMarkerIsRejectedAndNamed) {
  Fitted f = Synthesize(PerformerMotion::kWalk, 120, 0.0);
  WorldMarkers markers = f.frames.markers;
  const std::string label = f.synthesis.skeleton.markers[0].label;  // a pelvis marker
  const int column = markers.find(label);
  for (int frame = 40; frame < 50; ++frame) {
    markers.position(frame, column) += Eigen::Vector3d(0.3, 0.0, 0.0);  // a label swap's size
  }
  const MarkerIkResult r = SolveMarkerIk(f.synthesis.skeleton, markers, f.synthesis.trajectory);
  EXPECT_EQ(r.rejected[0], 10);
  for (std::size_t m = 1; m < r.rejected.size(); ++m) EXPECT_EQ(r.rejected[m], 0) << m;
  ASSERT_FALSE(r.messages.empty());
  EXPECT_THAT(r.messages[0], HasSubstr(label));
  EXPECT_THAT(r.messages[0], HasSubstr("frames 40, 41, 42, 43, 44, …"));
  // The outlier pulls with the Cauchy weight s²/d² ≈ 0.004 of an inlier: the other markers of
  // those frames stay within a few mm. rms over all markers includes the 0.3 m one.
  for (int frame = 40; frame < 50; ++frame) EXPECT_LE(r.rms_m[frame], 0.3 / std::sqrt(50.0) + 5e-3);
}

TEST(SolveMarkerIk, HiddenSegmentIsHeldByItsJoints) {
  Fitted f = Synthesize(PerformerMotion::kWalk, 120, 0.0);
  WorldMarkers markers = f.frames.markers;
  const Skeleton& skeleton = f.synthesis.skeleton;
  for (const SkeletonMarker& m : skeleton.markers) {
    if (m.segment != "hand_l") continue;
    for (int frame = 30; frame < 60; ++frame) {
      markers.position(frame, markers.find(m.label)) = Eigen::Vector3d::Constant(NAN);
    }
  }
  const MarkerIkResult r = SolveMarkerIk(skeleton, markers, f.synthesis.trajectory);
  const std::vector<std::string> hinges = skeleton.HingeNames();
  const int wrist =
      static_cast<int>(std::find(hinges.begin(), hinges.end(), "wrist_l") - hinges.begin());
  ASSERT_LT(wrist, static_cast<int>(hinges.size()));
  // Nothing sees the wrist in frames 30–59: it stays where frame 29 left it.
  for (int frame = 30; frame < 60; ++frame) {
    EXPECT_NEAR(r.trajectory.Angle(frame, wrist), r.trajectory.Angle(29, wrist), 1e-6) << frame;
  }
  // Every visible marker still fits, but for the hold's lag (tens of µm,
  // marker_placement_test.cc).
  EXPECT_LE(Max(r.rms_m), 5e-5);
}

TEST(SolveMarkerIk, NoisyWalkStaysNearTheNoiseAndContinuous) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  const Fitted f = Synthesize(PerformerMotion::kWalk, 600, 1.0, 0.05);
  const MarkerIkResult r =
      SolveMarkerIk(f.synthesis.skeleton, f.frames.markers, f.synthesis.trajectory);
  double sum = 0.0;
  int n = 0;
  for (double v : r.rms_m) {
    if (!std::isnan(v)) sum += v * v, ++n;
  }
  // 1 mm per coordinate is 1.73 mm in 3-D; a fit of 36 unknowns to ~180 coordinates leaves
  // √(1 − 36/180) of it, and the skeleton's own error (a few mm at the joints) adds a little:
  // the whole must stay under the noise itself.
  EXPECT_LE(std::sqrt(sum / n), 1.73e-3);
  // Continuous: at 120 Hz no hinge of a walk turns more than 0.25 rad (30 rad/s) in one frame.
  const std::size_t h = r.trajectory.hinges.size();
  for (int frame = 1; frame < r.trajectory.FrameCount(); ++frame) {
    for (std::size_t k = 0; k < h; ++k) {
      ASSERT_LE(std::abs(r.trajectory.Angle(frame, k) - r.trajectory.Angle(frame - 1, k)), 0.25)
          << r.trajectory.hinges[k] << " frame " << frame;
    }
  }
}

TEST(SolveMarkerIk, AnglesStayInsideTheRanges) {
  const Fitted f = Synthesize(PerformerMotion::kRom, 120, 0.0);
  Skeleton skeleton = f.synthesis.skeleton;
  // Narrow one hinge's range to its middle: the fit must hold it there, never beyond.
  SkeletonJoint& knee = *std::find_if(skeleton.joints.begin(), skeleton.joints.end(),
                                      [](const SkeletonJoint& j) { return j.name == "knee_l"; });
  HingeRange& range = knee.hinge_ranges[0];
  const double middle = 0.5 * (range.min + range.max);
  range.min = range.max = middle;
  MarkerIkOptions options;
  options.range_margin_rad = 0.01;
  const MarkerIkResult r = SolveMarkerIk(skeleton, f.frames.markers, f.synthesis.trajectory, options);
  const std::vector<std::string> hinges = skeleton.HingeNames();
  const int k = static_cast<int>(std::find(hinges.begin(), hinges.end(), range.hinge) - hinges.begin());
  for (int frame = 0; frame < r.trajectory.FrameCount(); ++frame) {
    EXPECT_GE(r.trajectory.Angle(frame, k), middle - 0.01 - 1e-12);
    EXPECT_LE(r.trajectory.Angle(frame, k), middle + 0.01 + 1e-12);
  }
}

TEST(SolveMarkerIk, BadOptionsAreNamed) {
  MarkerIkOptions options;
  options.robust_scale_m = 0;
  EXPECT_THROW(
      {
        try {
          options.Validate();
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("robust_scale_m"));
          throw;
        }
      },
      InputError);
}

}  // namespace
}  // namespace humsynth::synth
