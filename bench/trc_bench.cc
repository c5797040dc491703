// TRC reading speed: ReadTrc on the largest shared TRC and on a large generated one, each beside
// ReadFileBytes of the same file (pure I/O) in the same process, plus EncodeTrc.

#include <benchmark/benchmark.h>
#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/capture/trc.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "ratio_reporter.h"

namespace {

namespace fs = std::filesystem;
using humsynth::synth::MarkerCapture;

constexpr int kGeneratedFrames = 100000;
constexpr int kGeneratedMarkers = 41;  // the CMU marker set

/// ../shared/mocap/opensim_gait2354_trc/subject01_static.trc (495 kB, 300 frames x 49 markers),
/// found through $HUMSYNTH_SHARED_DIR or beside this repository; empty when absent.
std::string SharedTrcPath() {
  const char* env = std::getenv("HUMSYNTH_SHARED_DIR");
  const fs::path shared =
      env && *env ? fs::path(env)
                  : fs::path(__FILE__).parent_path().parent_path().parent_path() / "shared";
  const fs::path file = shared / "mocap/opensim_gait2354_trc/subject01_static.trc";
  return fs::exists(file) ? file.string() : std::string();
}

MarkerCapture GeneratedCapture() {
  MarkerCapture c;
  c.path = "generated.trc";
  c.format = "TRC";
  c.rate_hz = 120.0;
  c.units = "m";
  for (int k = 0; k < kGeneratedMarkers; ++k) c.labels.push_back("M" + std::to_string(k + 1));
  c.types.assign(kGeneratedMarkers, humsynth::synth::PointType::kMarker);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  c.positions.reserve(static_cast<std::size_t>(kGeneratedFrames) * kGeneratedMarkers);
  for (int i = 0; i < kGeneratedFrames * kGeneratedMarkers; ++i) {
    c.positions.emplace_back(u(rng), u(rng) + 1.0, u(rng));
  }
  return c;
}

std::string g_generated_path;  // set once the generated file exists, for removal at exit

/// The generated capture as a TRC file in mm, written once per process.
const std::string& GeneratedTrcPath() {
  static const std::string path = [] {
    const std::string p =
        (fs::temp_directory_path() / ("humsynth_trc_bench_" + std::to_string(::getpid()) + ".trc"))
            .string();
    humsynth::synth::WriteTrc(p, GeneratedCapture());
    g_generated_path = p;
    return p;
  }();
  return path;
}

void SetThroughput(benchmark::State& state, std::size_t bytes, int frames) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * frames,
                                                  benchmark::Counter::kIsRate);
}

void BM_ReadFileBytesShared(benchmark::State& state) {
  const std::string path = SharedTrcPath();
  if (path.empty()) {
    state.SkipWithError("../shared/mocap is absent (set HUMSYNTH_SHARED_DIR)");
    return;
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = humsynth::synth::ReadFileBytes(path);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  SetThroughput(state, bytes, 300);
}
BENCHMARK(BM_ReadFileBytesShared)->Unit(benchmark::kMicrosecond);

void BM_ReadTrcShared(benchmark::State& state) {
  const std::string path = SharedTrcPath();
  if (path.empty()) {
    state.SkipWithError("../shared/mocap is absent (set HUMSYNTH_SHARED_DIR)");
    return;
  }
  const std::size_t bytes = fs::file_size(path);
  int frames = 0;
  for (auto _ : state) {
    const MarkerCapture c = humsynth::synth::ReadTrc(path);
    frames = c.FrameCount();
    benchmark::DoNotOptimize(c.positions.data());
  }
  SetThroughput(state, bytes, frames);
}
BENCHMARK(BM_ReadTrcShared)->Unit(benchmark::kMicrosecond);

void BM_ReadFileBytesGenerated(benchmark::State& state) {
  const std::string& path = GeneratedTrcPath();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = humsynth::synth::ReadFileBytes(path);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  SetThroughput(state, bytes, kGeneratedFrames);
}
BENCHMARK(BM_ReadFileBytesGenerated)->Unit(benchmark::kMillisecond);

void BM_ReadTrcGenerated(benchmark::State& state) {
  const std::string& path = GeneratedTrcPath();
  const std::size_t bytes = fs::file_size(path);
  for (auto _ : state) {
    const MarkerCapture c = humsynth::synth::ReadTrc(path);
    benchmark::DoNotOptimize(c.positions.data());
  }
  SetThroughput(state, bytes, kGeneratedFrames);
}
BENCHMARK(BM_ReadTrcGenerated)->Unit(benchmark::kMillisecond);

void BM_EncodeTrcGenerated(benchmark::State& state) {
  const MarkerCapture c = GeneratedCapture();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = humsynth::synth::EncodeTrc(c);
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  SetThroughput(state, bytes, kGeneratedFrames);
}
BENCHMARK(BM_EncodeTrcGenerated)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  humsynth::bench::RatioReporter reporter;
  reporter.AddRatio("ReadTrc / ReadFileBytes, shared 495 kB file", "BM_ReadTrcShared",
                    "BM_ReadFileBytesShared");
  reporter.AddRatio("ReadTrc / ReadFileBytes, generated 100k frames", "BM_ReadTrcGenerated",
                    "BM_ReadFileBytesGenerated");
  reporter.AddRatio("EncodeTrc / ReadFileBytes, generated", "BM_EncodeTrcGenerated",
                    "BM_ReadFileBytesGenerated");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::error_code ignored;
  if (!g_generated_path.empty()) fs::remove(g_generated_path, ignored);
  return 0;
}
