#pragma once

/// Child processes of this program, a few at a time: how `batch` keeps a crash or a bad capture
/// from stopping the rest.

#include <functional>
#include <string>
#include <vector>

namespace humsynth::app {

struct ChildJob {
  std::vector<std::string> arguments;  ///< after the program's name, e.g. {"run", "a.c3d", …}
  std::string log_path;                ///< the child's stdout and stderr, truncated first
};

struct ChildOutcome {
  int exit_status = -1;  ///< its exit status, or −1 when a signal ended it
  int signal = 0;        ///< the signal that ended it, else 0
  double seconds = 0.0;  ///< wall time
};

/// Runs `/proc/self/exe` (this very binary) with each job's arguments, stdin from /dev/null, at
/// most `parallel` at once, in order of the list; calls `done(k, outcome)` in this process as job
/// k ends. Throws std::runtime_error when a child cannot be started at all.
void RunChildJobs(const std::vector<ChildJob>& jobs, int parallel,
                  const std::function<void(std::size_t, const ChildOutcome&)>& done);

}  // namespace humsynth::app
