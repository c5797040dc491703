#pragma once

#include <humsynth/synth/framing/segment_fit.h>
#include <humsynth/synth/model/marker_capture.h>
#include <humsynth/synth/model/marker_set.h>

#include <string>
#include <vector>

namespace humsynth::synth::internal {

struct Completion {
  MarkerCapture capture;
  MarkerSet set;
  std::vector<std::string> messages;
  bool changed = false;
};

/// Plug-in Gait and the CMU set put only two markers on the thigh (THI, KNE). Each marker moves
/// on a sphere about the hip centre in the pelvis frame, so the centre is found by a linear
/// least-squares sphere fit (the functional method) and added as a third, virtual marker
/// `<joint>_centre` moving with both segments. Done for every segment with exactly two markers
/// present whose parent segment is tracked, when the motion determines the centre to 15 mm.
Completion CompleteTwoMarkerSegments(const MarkerCapture& capture, const MarkerSet& set,
                                     const SegmentFitOptions& options);

}  // namespace humsynth::synth::internal
