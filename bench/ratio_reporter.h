#pragma once

// Google Benchmark's console output plus, at the end, each benchmark's time as a ratio against a
// baseline measured in the same process: on a shared, noisy machine ratios travel better than
// absolute times.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace humsynth::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  /// Report `name`'s time divided by `baseline`'s (run names as Google Benchmark prints them).
  void AddRatio(std::string label, std::string name, std::string baseline) {
    ratios_.push_back({std::move(label), std::move(name), std::move(baseline)});
  }

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration && run.iterations > 0) {
        // GetAdjustedRealTime is per iteration, in the run's own time unit.
        seconds_per_iteration_[run.benchmark_name()] =
            run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    if (ratios_.empty()) return;
    std::printf("\nRatios (time / baseline time, same process; < 1 is faster):\n");
    for (const Ratio& r : ratios_) {
      const auto a = seconds_per_iteration_.find(r.name);
      const auto b = seconds_per_iteration_.find(r.baseline);
      if (a == seconds_per_iteration_.end() || b == seconds_per_iteration_.end()) continue;
      std::printf("  %-44s %6.2f  (%s vs %s)\n", r.label.c_str(), a->second / b->second,
                  r.name.c_str(), r.baseline.c_str());
    }
  }

 private:
  struct Ratio {
    std::string label, name, baseline;
  };
  std::vector<Ratio> ratios_;
  std::map<std::string, double> seconds_per_iteration_;
};

}  // namespace humsynth::bench
