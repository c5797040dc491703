#pragma once

#include <humsynth/sim/replay.h>

#include <ostream>
#include <string>
#include <vector>

namespace humsynth::app {

struct ReplayCommandOptions {
  std::string dir;                       ///< holds avatar.xml, trajectory.csv, segments.csv
  std::string root = "driven";           ///< fixed or driven
  std::string mode = "both";             ///< kinematic, dynamic or both
  std::string gravity = "on";            ///< on or off
  double timestep_s = 0.0;               ///< 0: the model's own
  std::string feed_forward = "inverse";  ///< none, velocity or inverse
  double max_feed_forward_rad = sim::ReplayOptions{}.max_feed_forward_rad;
  /// Print a progress line on `log` (the caller sets it when stderr is a terminal).
  bool progress = false;
  /// Where the progress line goes; nullptr: `log`.
  std::ostream* progress_out = nullptr;
};

/// The work of `humsynth replay DIR` without its verdict: replays, writes DIR/tracking.csv and
/// DIR/tracking.json, prints and logs as RunReplay does, and returns the runs (a diverged run
/// included, so a caller can still report on it). Throws InputError for bad options or files.
std::vector<sim::ReplayRun> ReplayDir(const ReplayCommandOptions& options, std::ostream& out,
                                      std::ostream& log);

/// Throws std::runtime_error naming the first run that diverged, if any.
void ThrowIfDiverged(const std::vector<sim::ReplayRun>& runs);

/// `humsynth replay DIR`: replays DIR's trajectory on DIR's avatar in MuJoCo, writes
/// DIR/tracking.csv and DIR/tracking.json, prints a per-chain table to `out` and notes, MuJoCo's
/// warnings and any divergence to `log`. Throws InputError for bad options or files, and
/// std::runtime_error after writing the files when a replay diverged.
void RunReplay(const ReplayCommandOptions& options, std::ostream& out, std::ostream& log);

}  // namespace humsynth::app
