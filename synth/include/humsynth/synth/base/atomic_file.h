#pragma once

#include <string>
#include <string_view>

namespace humsynth::synth {

/// Writes `contents` to `path` whole or not at all: into a temporary file beside it, flushed,
/// then renamed over `path`. Throws std::runtime_error naming the path when any step fails
/// (the temporary file is removed).
void WriteFileAtomically(const std::string& path, std::string_view contents);

/// The whole file as bytes; throws InputError naming the path when it cannot be read.
std::string ReadFileBytes(const std::string& path);

}  // namespace humsynth::synth
