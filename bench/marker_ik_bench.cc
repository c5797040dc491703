// Whole-body marker fit throughput: capture frames per second on one core for the generated
// 60-marker performer (1 mm noise, 5 % gaps), every hinge and the root per frame, beside segment
// framing of the same clip (a rigid fit of every cluster per frame) as the baseline measured in
// the same process. Target: >= 20,000 frames/s (OpenSim's inverse kinematics runs at about 20).

#include <benchmark/benchmark.h>
#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/synthesis/marker_ik.h>
#include <humsynth/synth/synthesis/skeleton_synthesis.h>
#include <humsynth/synth/synthetic/performer.h>

#include <map>

#include "ratio_reporter.h"

namespace {

namespace hs = humsynth::synth;

struct Problem {
  hs::Performer performer;
  hs::SegmentFrames frames;
  hs::SynthesisResult synthesis;
};

const Problem& GetProblem(int frames) {
  static std::map<int, Problem> cache;
  auto it = cache.find(frames);
  if (it == cache.end()) {
    hs::PerformerOptions options;
    options.motion = hs::PerformerMotion::kWalk;
    options.frames = frames;
    options.noise_mm = 1.0;
    options.gaps = 0.05;
    Problem p{hs::GeneratePerformer(options), {}, {}};
    p.frames = hs::FitSegmentFrames(p.performer.markers, p.performer.marker_set);
    hs::SynthesisOptions synthesis;
    synthesis.angles = hs::AngleSource::kSegments;
    p.synthesis = hs::SynthesizeSkeleton(p.frames, synthesis);
    it = cache.emplace(frames, std::move(p)).first;
  }
  return it->second;
}

void BM_MarkerIk(benchmark::State& state) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  int steps = 0;
  for (auto _ : state) {
    const hs::MarkerIkResult r =
        hs::SolveMarkerIk(p.synthesis.skeleton, p.frames.markers, p.synthesis.trajectory);
    steps = r.iterations;
    benchmark::DoNotOptimize(r.trajectory.angles.data());
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * state.range(0), benchmark::Counter::kIsRate);
  state.counters["steps/frame"] = static_cast<double>(steps) / static_cast<double>(state.range(0));
  state.counters["markers"] = static_cast<double>(p.synthesis.skeleton.markers.size());
}
BENCHMARK(BM_MarkerIk)->Arg(2400)->Unit(benchmark::kMillisecond);

void BM_SegmentFraming(benchmark::State& state) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto frames = hs::FitSegmentFrames(p.performer.markers, p.performer.marker_set);
    benchmark::DoNotOptimize(frames.segments.data());
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * state.range(0), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SegmentFraming)->Arg(2400)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  humsynth::bench::RatioReporter reporter;
  reporter.AddRatio("marker fit / segment framing, 2,400 frames", "BM_MarkerIk/2400",
                    "BM_SegmentFraming/2400");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
