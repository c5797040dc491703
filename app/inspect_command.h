#pragma once

#include <ostream>
#include <string>

namespace humsynth::app {

struct InspectOptions {
  std::string capture;
  bool json = false;
  int frame = 0;  ///< the frame whose positions --json lists, counted from 0
  /// Also fit the segment frames and say which segments the markers track (text output only).
  bool segments = false;
  std::string markerset;  ///< --markerset: a built-in name or a file; empty: automatic
  std::string up;         ///< --up x|y|z; empty: the format's convention
};

/// `humsynth inspect CAPTURE [--json] [--frame K]`: what the file holds (docs/file-formats.md).
/// Throws InputError for unreadable files or a frame outside the capture.
void RunInspect(const InspectOptions& options, std::ostream& out);

}  // namespace humsynth::app
