// Skeleton refinement (synthesis/skeleton_refinement.h) on one core: the bundle adjustment of the
// 60-marker generated performer's structure and markers on 200 and 400 frames, beside the
// per-joint synthesis of the same capture (segment fitting included) measured in the same
// process; and 400 frames chosen from a capture four times as long, which must cost the same.
//
// Target: refinement on 400 frames in at most 1 s (measured figures: docs/benchmarks.md). The CPU
// column counts every thread of the process, CHOLMOD's own OpenMP workers among them.

#include <benchmark/benchmark.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/synthesis/skeleton_refinement.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>

#include <map>

#include "ratio_reporter.h"

namespace {

namespace hs = humsynth::synth;

// A walk with 1 mm marker noise, its segment frames and the per-joint synthesis, made once.
struct Capture {
  hs::Performer performer;
  hs::SegmentFrames frames;
  hs::SynthesisResult synthesis;
};

// The per-joint synthesis and its segment-frame trajectory, what SynthesizeSkeleton hands the
// refinement: neither refined nor fitted to the markers afterwards.
hs::SynthesisOptions PerJointOnly() {
  hs::SynthesisOptions options;
  options.refine = false;
  options.angles = hs::AngleSource::kSegments;
  return options;
}

const Capture& GetCapture(int frames) {
  static std::map<int, Capture> cache;
  auto it = cache.find(frames);
  if (it == cache.end()) {
    hs::PerformerOptions options;
    options.motion = hs::PerformerMotion::kWalk;
    options.frames = frames;
    options.noise_mm = 1.0;
    options.seed = 3;
    Capture c;
    c.performer = hs::GeneratePerformer(options);
    c.frames = hs::FitSegmentFrames(c.performer.markers, c.performer.marker_set);
    c.synthesis = hs::SynthesizeSkeleton(c.frames, PerJointOnly());
    it = cache.emplace(frames, std::move(c)).first;
  }
  return it->second;
}

// range(0): capture frames; range(1): frames refined on.
void BM_Refinement(benchmark::State& state) {
  const Capture& c = GetCapture(static_cast<int>(state.range(0)));
  hs::RefinementOptions options;
  options.frames = static_cast<int>(state.range(1));
  int iterations = 0;
  double rms = 0.0;
  for (auto _ : state) {
    const hs::RefinementResult r =
        hs::RefineSkeleton(c.synthesis.skeleton, c.frames.markers, c.synthesis.trajectory, options);
    iterations = r.iterations;
    rms = r.rms_after_m;
    benchmark::DoNotOptimize(r.skeleton.joints.data());
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * state.range(1), benchmark::Counter::kIsRate);
  state.counters["LM iterations"] = iterations;
  state.counters["rms mm"] = 1e3 * rms;
  state.counters["markers"] = static_cast<double>(c.synthesis.skeleton.markers.size());
}
BENCHMARK(BM_Refinement)
    ->Args({1200, 200})
    ->Args({1200, 400})
    ->Args({4800, 400})
    ->Unit(benchmark::kMillisecond);

// The baseline: segment fitting and the per-joint synthesis of the same 1,200 frames.
void BM_PerJointSynthesis(benchmark::State& state) {
  const Capture& c = GetCapture(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const hs::SegmentFrames frames =
        hs::FitSegmentFrames(c.performer.markers, c.performer.marker_set);
    const hs::SynthesisResult r = hs::SynthesizeSkeleton(frames, PerJointOnly());
    benchmark::DoNotOptimize(r.trajectory.angles.data());
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * state.range(0), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PerJointSynthesis)->Arg(1200)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  humsynth::bench::RatioReporter reporter;
  reporter.AddRatio("refinement, 400 frames / per-joint synthesis", "BM_Refinement/1200/400",
                    "BM_PerJointSynthesis/1200");
  reporter.AddRatio("refinement, 400 / 200 frames (2 = linear)", "BM_Refinement/1200/400",
                    "BM_Refinement/1200/200");
  reporter.AddRatio("400 frames of 4,800 / of 1,200 (1 = flat)", "BM_Refinement/4800/400",
                    "BM_Refinement/1200/400");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
