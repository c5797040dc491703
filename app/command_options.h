#pragma once

/// The options `synth`, `replay`, `run`, `demo` and `batch` share, declared once so every command
/// that runs a stage takes that stage's options with the same names, checks and help.

#include <CLI/CLI.hpp>
#include <string>

#include "replay_command.h"
#include "synth_command.h"

namespace humsynth::app {

/// What synth's options hold as typed where SynthOptions holds something else: the reference
/// frame (−1 when absent) and the words of the options that name a choice. ApplyTo puts them into
/// SynthOptions once the command line is parsed, through the library's parse functions, so a
/// wrong word gets the library's message (InputError: exit status 2).
struct SynthCommandLine {
  int reference_frame = -1;
  std::string loss{synth::RobustLossName(synth::JointSynthesisOptions{}.loss)};
  std::string solver{synth::JointSolverName(synth::JointSynthesisOptions{}.solver)};
  std::string frames_used{synth::FrameSelectionName(SynthOptions{}.frame_selection)};
  std::string angles{synth::AngleSourceName(SynthOptions{}.angles)};
  std::string refine = SynthOptions{}.refine ? "on" : "off";

  void ApplyTo(SynthOptions& synth) const;
};

/// synth's options except the capture and -o: --markerset, --bvh-map, --up, --reference-frame,
/// --topology, --translation-scale, --loss, --loss-scale, --solver, --frames-used, --max-frames,
/// --repeats, --angles, --refine, --compare-topologies, --mass; those SynthOptions holds otherwise
/// go to `line`.
void AddSynthOptions(CLI::App& command, SynthOptions& synth, SynthCommandLine& line);

/// replay's options except the folder: --root, --mode, --gravity, --timestep, --feed-forward.
void AddReplayOptions(CLI::App& command, ReplayCommandOptions& replay);

}  // namespace humsynth::app
