// How far synthesis lands from a generated performer's true skeleton (in the world at the
// reference configuration, and in the segments the axes are fixed to), with the child offset and
// reference fit (humsynth's default) and with the paper's model X = J(θ), over several seeds: the
// numbers behind README's "The reference frame's own noise". A plain program (accuracy, not speed).
//
//   reference_noise_study [--seeds N] [--frames N] [--noise MM] [--motion NAME]

#include <humsynth/synth/synthetic/performer.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/analysis/skeleton_comparison.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

namespace hs = humsynth::synth;

constexpr double kDeg = 180.0 / 3.14159265358979323846;

hs::WorstDeviations Compare(const hs::SynthesisResult& found, const hs::SegmentFrames& frames,
                            const hs::Performer& p) {
  return hs::Worst(hs::CompareToTruth(found.skeleton, frames, p.truth, p.true_segments));
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 8;
  hs::PerformerOptions options;
  options.motion = hs::PerformerMotion::kRom;
  options.frames = 1200;
  options.noise_mm = 1.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--seeds") {
      seeds = std::atoi(argv[i + 1]);
    } else if (flag == "--frames") {
      options.frames = std::atoi(argv[i + 1]);
    } else if (flag == "--noise") {
      options.noise_mm = std::atof(argv[i + 1]);
    } else if (flag == "--motion") {
      options.motion = hs::ParsePerformerMotion(argv[i + 1], "--motion");
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  std::printf(
      "%s, %d frames, %.1f mm noise; worst per skeleton. S centres and \"world\" axes\n"
      "in the world at the reference; \"segment\" axes in the segment each is fixed to\n",
      std::string(hs::PerformerMotionName(options.motion)).c_str(), options.frames,
      options.noise_mm);
  std::printf("%-5s | %-44s | %s\n", "seed", "humsynth: S mm  T world  R world  T seg  R seg",
              "paper's model: S mm  T world  R world  T seg  R seg");
  for (int seed = 1; seed <= seeds; ++seed) {
    options.seed = seed;
    const hs::Performer p = hs::GeneratePerformer(options);
    const hs::SegmentFrames frames = hs::FitSegmentFrames(p.markers, p.marker_set);
    // The per-joint synthesis' two models; refinement on the markers takes either to the same
    // bundle optimum, so both are compared before it.
    hs::SynthesisOptions per_joint;
    per_joint.refine = false;
    const hs::WorstDeviations ours = Compare(hs::SynthesizeSkeleton(frames, per_joint), frames, p);
    hs::SynthesisOptions paper = per_joint;
    paper.joint.child_offset = false;
    const hs::WorstDeviations theirs = Compare(hs::SynthesizeSkeleton(frames, paper), frames, p);
    std::printf("%-5d | %14.2f %8.3f %8.3f %6.3f %6.3f | %19.2f %8.3f %8.3f %6.3f %6.3f\n", seed,
                1e3 * ours.s_centre_m, kDeg * ours.t_world_rad, kDeg * ours.r_world_rad,
                kDeg * ours.t_segment_rad, kDeg * ours.r_segment_rad, 1e3 * theirs.s_centre_m,
                kDeg * theirs.t_world_rad, kDeg * theirs.r_world_rad, kDeg * theirs.t_segment_rad,
                kDeg * theirs.r_segment_rad);
  }
  return 0;
}
