#pragma once

#include <ostream>
#include <string>

namespace humsynth::app {

struct InspectOptions {
  std::string capture;
  bool json = false;
  int frame = 0;  ///< the frame whose positions --json lists, counted from 0
};

/// `humsynth inspect CAPTURE [--json] [--frame K]`: what the file holds (DESIGN.md). Throws
/// InputError for unreadable files or a frame outside the capture.
void RunInspect(const InspectOptions& options, std::ostream& out);

}  // namespace humsynth::app
