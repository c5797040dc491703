#pragma once

/// `humsynth run CAPTURE -o DIR`: the whole pipeline in one process (inspect, segment frames,
/// synthesis, avatar, kinematic and dynamic replay, report.html), into a folder that appears whole
/// or not at all.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "replay_command.h"
#include "run_report.h"
#include "run_summary.h"
#include "synth_command.h"

namespace humsynth::app {

struct RunOptions {
  SynthOptions synth;           ///< synth.output is ignored: the run writes into its folder
  ReplayCommandOptions replay;  ///< replay.dir is ignored, likewise
  std::string output;           ///< DIR
  bool force = false;           ///< replace an existing DIR
  bool progress = false;        ///< stage and percent lines on `err` (main: a terminal, no --quiet)
};

/// Runs every stage writing into `folder` (which must exist): synth's files, tracking.csv and
/// .json, run.log (every message of the stages), run.json (the summary) and report.html with
/// pictures. Each stage hands its results to the next in memory (the avatar is compiled from its
/// MJCF text, the replays and pictures get the trajectory and segment frames as values), so no
/// file of the folder is read back; the report's notes are the stages' messages. Returns the
/// summary; a diverged replay is status "diverged", not an exception. Throws InputError for bad
/// input (after writing the stages' messages to `err`).
RunSummary RunIntoFolder(const RunOptions& options, const std::filesystem::path& folder,
                         std::ostream& err);

/// `humsynth run`: RunIntoFolder in a staging folder beside DIR, renamed to DIR when complete;
/// prints the summary table and where the report is to `out`. Throws InputError before any work
/// when DIR exists without `force`; std::runtime_error after committing when a replay diverged.
RunSummary RunCapture(const RunOptions& options, std::ostream& out, std::ostream& err);

/// The lines of `out` that tell where the report and avatar are, and how to open them.
void PrintWhereToLook(const std::string& dir, std::ostream& out);

}  // namespace humsynth::app
