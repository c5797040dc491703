#pragma once

#include <humsynth/synth/synthetic/performer.h>

#include <ostream>
#include <string>

#include "run_command.h"

namespace humsynth::app {

struct DemoOptions {
  /// The performer: a walk with 1 mm marker noise and 2 % of the samples missing, as a real
  /// laboratory capture would be; 600 frames at 120 Hz (5 s).
  synth::PerformerOptions performer = [] {
    synth::PerformerOptions p;
    p.motion = synth::PerformerMotion::kWalk;
    p.noise_mm = 1.0;
    p.gaps = 0.02;
    return p;
  }();
  RunOptions run;  ///< run.output is DIR, replaced if it exists (a demo is made to be rerun)
};

/// `humsynth demo`: generates the performer into DIR/performer/ and runs the whole pipeline on
/// its capture.c3d into DIR, inside one staging folder renamed to DIR at the end.
RunSummary RunDemo(const DemoOptions& options, std::ostream& out, std::ostream& err);

}  // namespace humsynth::app
