#pragma once

/// The options `synth`, `replay`, `run`, `demo` and `batch` share, declared once so every command
/// that runs a stage takes that stage's options with the same names, checks and help.

#include <CLI/CLI.hpp>

#include "replay_command.h"
#include "synth_command.h"

namespace humsynth::app {

/// synth's options except the capture and -o: --markerset, --bvh-map, --up, --reference-frame
/// (into `reference_frame`, −1 when absent), --topology, --translation-scale, --loss,
/// --loss-scale, --solver, --frames-used, --max-frames, --repeats, --compare-topologies, --mass.
void AddSynthOptions(CLI::App& command, SynthOptions& synth, int& reference_frame);

/// replay's options except the folder: --root, --mode, --gravity, --timestep, --feed-forward.
void AddReplayOptions(CLI::App& command, ReplayCommandOptions& replay);

}  // namespace humsynth::app
