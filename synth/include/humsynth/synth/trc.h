#pragma once

/// TRC marker files (OpenSim, MOTEK, Motion Analysis): tab-separated text with a 5-line header.

#include <humsynth/synth/marker_capture.h>

#include <string>
#include <string_view>

namespace humsynth::synth {

/// Reads `path`; throws InputError naming the file and the line (and column) at fault.
MarkerCapture ReadTrc(const std::string& path);

/// Parses TRC text; `path` is used only in messages and MarkerCapture::path.
MarkerCapture ParseTrc(std::string_view text, const std::string& path);

struct TrcWriteOptions {
  std::string units = "mm";  ///< "mm", "cm" or "m"
};

/// The TRC text of `capture`, missing samples as empty cells.
std::string EncodeTrc(const MarkerCapture& capture, const TrcWriteOptions& options = {});

/// EncodeTrc written atomically to `path`.
void WriteTrc(const std::string& path, const MarkerCapture& capture,
              const TrcWriteOptions& options = {});

}  // namespace humsynth::synth
