#pragma once

#include <ostream>
#include <string>

namespace humsynth::app {

struct ReplayCommandOptions {
  std::string dir;                       ///< holds avatar.xml, trajectory.csv, segments.csv
  std::string root = "driven";           ///< fixed or driven
  std::string mode = "both";             ///< kinematic, dynamic or both
  std::string gravity = "on";            ///< on or off
  double timestep_s = 0.0;               ///< 0: the model's own
  std::string feed_forward = "inverse";  ///< none, velocity or inverse
  /// Print a progress line on `log` (the caller sets it when stderr is a terminal).
  bool progress = false;
};

/// `humsynth replay DIR`: replays DIR's trajectory on DIR's avatar in MuJoCo, writes
/// DIR/tracking.csv and DIR/tracking.json, prints a per-chain table to `out` and notes, MuJoCo's
/// warnings and any divergence to `log`. Throws InputError for bad options or files, and
/// std::runtime_error after writing the files when a replay diverged.
void RunReplay(const ReplayCommandOptions& options, std::ostream& out, std::ostream& log);

}  // namespace humsynth::app
