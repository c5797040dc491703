// The whole path on generated performers, through real files: capture.c3d written, synthesized
// (per-joint synthesis, refinement on the markers, the whole-body marker fit), avatar.xml loaded
// in MuJoCo and replayed kinematically, and the avatar's marker sites compared with the captured
// markers. The marker error is what users compare tools by; these bounds say how close it comes
// to the noise the markers carry.

#include <gtest/gtest.h>
#include <humsynth/synth/synthetic/performer.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "replay_command.h"
#include "synth_command.h"
#include "support/test_support.h"

namespace humsynth::app {
namespace {

namespace fs = std::filesystem;

// Kinematic replay's marker rms over the whole capture, metres.
double KinematicMarkerRms(synth::PerformerMotion motion, int frames, double noise_mm) {
  const fs::path dir = fs::temp_directory_path() /
                       ("marker_accuracy_test_" + std::to_string(getpid()) + "_" +
                        std::string(synth::PerformerMotionName(motion)));
  fs::remove_all(dir);
  synth::PerformerOptions performer;
  performer.motion = motion;
  performer.frames = frames;
  performer.noise_mm = noise_mm;
  synth::WritePerformer(synth::GeneratePerformer(performer), (dir / "in").string());
  SynthOptions options;
  options.capture.capture = (dir / "in" / "capture.c3d").string();
  options.output = (dir / "out").string();
  std::ostringstream quiet;
  RunSynth(options, quiet, quiet);
  ReplayCommandOptions replay;
  replay.dir = options.output;
  replay.mode = "kinematic";
  const std::vector<sim::ReplayRun> runs = ReplayDir(replay, quiet, quiet);
  fs::remove_all(dir);
  EXPECT_EQ(runs.size(), 1u);
  if (runs.empty()) return 1.0;
  EXPECT_EQ(runs[0].marker_summary.frames, frames * 60);  // 60 markers, none hidden
  return runs[0].marker_summary.rms_m;
}

TEST(MarkerAccuracy, NoiseFreeWalkIsFollowedToAHundredthOfAMillimetre) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // Noise-free markers ride on the true skeleton exactly; synthesis and the fit recover it to
  // their solvers' tolerances (micrometres), so 0.01 mm leaves room only for rounding.
  EXPECT_LE(KinematicMarkerRms(synth::PerformerMotion::kWalk, 400, 0.0), 1e-5);
}

class NoisyMarkers : public ::testing::TestWithParam<synth::PerformerMotion> {};

TEST_P(NoisyMarkers, AreFollowedWithinTheirOwnNoise) {
  HUMSYNTH_SKIP_UNDER_SANITIZERS();
  // 1 mm of noise per coordinate is √3 = 1.73 mm of 3-D distance. The fit of each frame's 33
  // unknowns to ~180 coordinates takes up some of it (a perfect model would leave about
  // √(1 − 33/180)·1.73 = 1.57 mm); what the structure misses adds to it. 2.0 mm: the structure's
  // share stays a fraction of the noise.
  EXPECT_LE(KinematicMarkerRms(GetParam(), 1200, 1.0), 2.0e-3);
}

INSTANTIATE_TEST_SUITE_P(Motions, NoisyMarkers,
                         ::testing::Values(synth::PerformerMotion::kWalk,
                                           synth::PerformerMotion::kDance,
                                           synth::PerformerMotion::kRom),
                         [](const auto& info) {
                           return std::string(synth::PerformerMotionName(info.param));
                         });

}  // namespace
}  // namespace humsynth::app
