#pragma once

/// Reading a capture file by its extension.

#include <humsynth/synth/model/marker_capture.h>

#include <string>

namespace humsynth::synth {

/// Reads a marker capture, choosing the reader by the file's extension (.c3d, .trc; any case); in
/// a C3D file, Plug-in Gait's modelled points are marked as such (MarkPlugInGaitModeledPoints).
/// Throws InputError naming the file for unknown extensions and for malformed content.
MarkerCapture ReadMarkerCapture(const std::string& path);

/// Marks Plug-in Gait's modelled points that no parameter lists (the segment origin and axis
/// points `<L|R>?<segment><O|A|L|P>` such as PELO, LFEA, HEDP, and CentreOfMass*) as kModeled.
void MarkPlugInGaitModeledPoints(MarkerCapture& capture);

}  // namespace humsynth::synth
