// Baseline speed of the dual-quaternion core: products, point transforms and an S-T-R chain, each
// beside the same work done with Eigen::Isometry3d (4x4 affine maths) in the same process.

#include <benchmark/benchmark.h>
#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/example_chains.h>
#include <humsynth/synth/model/joint_models.h>

#include <random>
#include <vector>

#include "ratio_reporter.h"

namespace {

using humsynth::synth::DualQuaterniond;

constexpr int kBatch = 1024;  // operations per iteration, so loop overhead is amortised

struct Sample {
  std::vector<DualQuaterniond> dq;
  std::vector<Eigen::Isometry3d> iso;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<double>> angles;  // 6 per arm pose
};

const Sample& GetSample() {
  static const Sample sample = [] {
    Sample s;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < kBatch; ++i) {
      const Eigen::Quaterniond r = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
      const Eigen::Vector3d t(n(rng), n(rng), n(rng));
      s.dq.push_back(DualQuaterniond::FromRotationTranslation(r, t));
      s.iso.push_back(s.dq.back().toIsometry());
      s.points.emplace_back(n(rng), n(rng), n(rng));
      std::vector<double> a(6);
      for (double& x : a) x = n(rng);
      s.angles.push_back(a);
    }
    return s;
  }();
  return sample;
}

void SetRate(benchmark::State& state, const char* what) {
  state.counters[what] = benchmark::Counter(static_cast<double>(state.iterations()) * kBatch,
                                            benchmark::Counter::kIsRate);
}

void BM_DqProduct(benchmark::State& state) {
  const Sample& s = GetSample();
  DualQuaterniond acc;
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) acc = s.dq[i] * s.dq[(i + 1) % kBatch];
    benchmark::DoNotOptimize(acc);
  }
  SetRate(state, "products/s");
}
BENCHMARK(BM_DqProduct);

void BM_IsometryProduct(benchmark::State& state) {
  const Sample& s = GetSample();
  Eigen::Isometry3d acc;
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) acc = s.iso[i] * s.iso[(i + 1) % kBatch];
    benchmark::DoNotOptimize(acc);
  }
  SetRate(state, "products/s");
}
BENCHMARK(BM_IsometryProduct);

void BM_DqTransformPoint(benchmark::State& state) {
  const Sample& s = GetSample();
  Eigen::Vector3d acc;
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) acc = s.dq[i].transformPoint(s.points[i]);
    benchmark::DoNotOptimize(acc);
  }
  SetRate(state, "points/s");
}
BENCHMARK(BM_DqTransformPoint);

void BM_IsometryTransformPoint(benchmark::State& state) {
  const Sample& s = GetSample();
  Eigen::Vector3d acc;
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) acc = s.iso[i] * s.points[i];
    benchmark::DoNotOptimize(acc);
  }
  SetRate(state, "points/s");
}
BENCHMARK(BM_IsometryTransformPoint);

// Eq. (6) for one arm: base · Ŝ(θ1..3) · T̂(θ4, θ5) · R̂(θ6), all three link displacements.
void BM_StrChainDualQuaternion(benchmark::State& state) {
  const Sample& s = GetSample();
  const humsynth::synth::Chain arm = humsynth::synth::ExampleLeftArm();
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      auto links = humsynth::synth::LinkDisplacements(arm, s.dq[i], s.angles[i]);
      benchmark::DoNotOptimize(links.data());
    }
  }
  SetRate(state, "chains/s");
}
BENCHMARK(BM_StrChainDualQuaternion);

// The same arm the way a robotics tree composes it: body frames at the joint centres, each hinge
// an Eigen::AngleAxis in the moving frame (what MuJoCo and most kinematics libraries do).
void BM_StrChainIsometry(benchmark::State& state) {
  const Sample& s = GetSample();
  const humsynth::synth::Chain arm = humsynth::synth::ExampleLeftArm();
  std::vector<Eigen::Isometry3d> links(arm.joints.size());
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      Eigen::Isometry3d pose = s.iso[i];
      Eigen::Vector3d parent = Eigen::Vector3d::Zero();
      const double* theta = s.angles[i].data();
      for (std::size_t k = 0; k < arm.joints.size(); ++k) {
        const auto& joint = arm.joints[k];
        pose = pose * Eigen::Translation3d(joint.center - parent);
        for (const Eigen::Vector3d& axis : joint.axes)
          pose = pose * Eigen::AngleAxisd(*theta++, axis);
        parent = joint.center;
        links[k] = pose;
      }
      benchmark::DoNotOptimize(links.data());
    }
  }
  SetRate(state, "chains/s");
}
BENCHMARK(BM_StrChainIsometry);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  humsynth::bench::RatioReporter reporter;
  reporter.AddRatio("DQ product / Isometry3d product", "BM_DqProduct", "BM_IsometryProduct");
  reporter.AddRatio("DQ point transform / Isometry3d", "BM_DqTransformPoint",
                    "BM_IsometryTransformPoint");
  reporter.AddRatio("S-T-R chain, Eq. (6) / body-frame Isometry3d", "BM_StrChainDualQuaternion",
                    "BM_StrChainIsometry");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
