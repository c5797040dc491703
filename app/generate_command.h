#pragma once

#include <humsynth/synth/synthetic/performer.h>

#include <ostream>
#include <string>

namespace humsynth::app {

/// `humsynth generate … -o DIR`: writes a synthetic performer (docs/file-formats.md) and says what
/// it wrote.
void RunGenerate(const synth::PerformerOptions& options, const std::string& dir, std::ostream& out);

}  // namespace humsynth::app
