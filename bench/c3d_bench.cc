// C3D reading speed on the largest shared capture (func_hip_knee_qtm/right_hip.c3d: 73 markers,
// 1690 frames, interleaved analog), beside ReadFileBytes of the same file in the same process:
// the ratio is the parse overhead over pure I/O. Without ../shared a synthetic file of the same
// shape is written to the temporary folder instead. Also times EncodeC3d and ParseC3d from memory.

#include <benchmark/benchmark.h>
#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/capture/c3d.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "ratio_reporter.h"

namespace {

namespace fs = std::filesystem;
using humsynth::synth::MarkerCapture;

MarkerCapture SyntheticCapture(int frames, int points) {
  MarkerCapture c;
  c.rate_hz = 100.0;
  for (int i = 0; i < points; ++i) c.labels.push_back("M" + std::to_string(i));
  c.types.assign(points, humsynth::synth::PointType::kMarker);
  c.positions.resize(static_cast<std::size_t>(frames) * points);
  for (std::size_t k = 0; k < c.positions.size(); ++k) {
    const double t = 0.01 * static_cast<double>(k / points);
    c.positions[k] = Eigen::Vector3d(std::sin(t + k % points), std::cos(t), 1.0 + 0.1 * t);
  }
  return c;
}

/// The file every benchmark reads: the shared capture, or a synthetic stand-in.
const std::string& BenchFile() {
  static const std::string path = [] {
    const char* env = std::getenv("HUMSYNTH_SHARED_DIR");
    const fs::path shared = env && *env
                                ? fs::path(env)
                                : fs::path(__FILE__).parent_path().parent_path() / ".." / "shared";
    const fs::path real = shared / "mocap" / "func_hip_knee_qtm" / "right_hip.c3d";
    if (fs::exists(real)) return real.string();
    const fs::path stand_in = fs::temp_directory_path() / "humsynth_c3d_bench.c3d";
    humsynth::synth::WriteC3d(stand_in.string(), SyntheticCapture(1690, 73));
    std::fprintf(stderr, "no ../shared/mocap: benchmarking a synthetic %s\n",
                 stand_in.string().c_str());
    return stand_in.string();
  }();
  return path;
}

void SetCounters(benchmark::State& state, std::size_t bytes, int frames) {
  state.counters["bytes/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(bytes),
                         benchmark::Counter::kIsRate, benchmark::Counter::kIs1000);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * frames,
                                                  benchmark::Counter::kIsRate);
}

int FrameCount() {
  static const int frames = humsynth::synth::ReadC3d(BenchFile()).FrameCount();
  return frames;
}

void BM_ReadFileBytes(benchmark::State& state) {
  const std::string& path = BenchFile();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string data = humsynth::synth::ReadFileBytes(path);
    bytes = data.size();
    benchmark::DoNotOptimize(data.data());
  }
  SetCounters(state, bytes, FrameCount());
}
BENCHMARK(BM_ReadFileBytes);

void BM_ReadC3d(benchmark::State& state) {
  const std::string& path = BenchFile();
  const std::size_t bytes = fs::file_size(path);
  for (auto _ : state) {
    const MarkerCapture c = humsynth::synth::ReadC3d(path);
    benchmark::DoNotOptimize(c.positions.data());
  }
  SetCounters(state, bytes, FrameCount());
}
BENCHMARK(BM_ReadC3d);

void BM_ParseC3dFromMemory(benchmark::State& state) {
  const std::string data = humsynth::synth::ReadFileBytes(BenchFile());
  for (auto _ : state) {
    const MarkerCapture c = humsynth::synth::ParseC3d(data, BenchFile());
    benchmark::DoNotOptimize(c.positions.data());
  }
  SetCounters(state, data.size(), FrameCount());
}
BENCHMARK(BM_ParseC3dFromMemory);

void BM_EncodeC3d(benchmark::State& state) {
  const MarkerCapture c = humsynth::synth::ReadC3d(BenchFile());
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string data = humsynth::synth::EncodeC3d(c);
    bytes = data.size();
    benchmark::DoNotOptimize(data.data());
  }
  SetCounters(state, bytes, c.FrameCount());
}
BENCHMARK(BM_EncodeC3d);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("C3D file: %s\n", BenchFile().c_str());
  humsynth::bench::RatioReporter reporter;
  reporter.AddRatio("ReadC3d / ReadFileBytes (same file)", "BM_ReadC3d", "BM_ReadFileBytes");
  reporter.AddRatio("ParseC3d from memory / ReadFileBytes", "BM_ParseC3dFromMemory",
                    "BM_ReadFileBytes");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
