// Segment-frame fitting throughput: capture frames per second for all 15 segments on one core,
// beside a baseline that only averages each cluster's visible markers (the least work that still
// touches every sample), measured in the same process.

#include <benchmark/benchmark.h>
#include <humsynth/synth/synthetic/performer.h>
#include <humsynth/synth/framing/segment_fit.h>

#include <map>

#include "ratio_reporter.h"

namespace {

using humsynth::synth::Performer;

const Performer& GetPerformer(int frames) {
  static std::map<int, Performer> cache;
  auto it = cache.find(frames);
  if (it == cache.end()) {
    humsynth::synth::PerformerOptions options;
    options.motion = humsynth::synth::PerformerMotion::kDance;
    options.frames = frames;
    options.noise_mm = 1.0;
    options.gaps = 0.05;
    it = cache.emplace(frames, humsynth::synth::GeneratePerformer(options)).first;
  }
  return it->second;
}

void BM_FitSegmentFrames(benchmark::State& state) {
  const Performer& p = GetPerformer(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto frames = humsynth::synth::FitSegmentFrames(p.markers, p.marker_set);
    benchmark::DoNotOptimize(frames.segments.data());
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * state.range(0), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FitSegmentFrames)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_ClusterCentroids(benchmark::State& state) {
  const Performer& p = GetPerformer(static_cast<int>(state.range(0)));
  std::vector<std::vector<int>> clusters;
  for (const auto& [segment, labels] : p.marker_set.segments) {
    std::vector<int> points;
    for (const std::string& label : labels) points.push_back(p.markers.MarkerIndex(label));
    clusters.push_back(points);
  }
  const int frames = p.markers.FrameCount();
  std::vector<Eigen::Vector3d> centroids(clusters.size() * frames);
  for (auto _ : state) {
    for (int f = 0; f < frames; ++f) {
      for (std::size_t c = 0; c < clusters.size(); ++c) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
        for (int point : clusters[c]) {
          if (p.markers.Visible(f, point)) sum += p.markers.position(f, point), ++n;
        }
        centroids[f * clusters.size() + c] = sum / std::max(n, 1);
      }
    }
    benchmark::DoNotOptimize(centroids.data());
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * state.range(0), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClusterCentroids)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  humsynth::bench::RatioReporter reporter;
  reporter.AddRatio("segment fit / centroids, 10,000 frames", "BM_FitSegmentFrames/10000",
                    "BM_ClusterCentroids/10000");
  reporter.AddRatio("segment fit 10,000 / 1,000 frames (10 = linear)", "BM_FitSegmentFrames/10000",
                    "BM_FitSegmentFrames/1000");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
