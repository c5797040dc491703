#pragma once

/// segments.csv (docs/file-formats.md): the captured segment frames a run writes beside
/// trajectory.csv, written and read.

#include <humsynth/synth/model/segment_frames.h>

#include <string>
#include <vector>

namespace humsynth::synth {

/// segments.csv (docs/file-formats.md): `time` then `<segment>_x,_y,_z,_qw,_qx,_qy,_qz` for every
/// segment of Segments(), empty cells where a segment is not tracked.
std::string SegmentFramesToCsv(const SegmentFrames& frames);
void WriteSegmentFrames(const std::string& path, const SegmentFrames& frames);

/// Parses segments.csv text; `path` names it in messages and becomes `source`. The header is
/// `time` then seven columns `<segment>_x,_y,_z,_qw,_qx,_qy,_qz` per segment (any of Segments(),
/// each once, in any order). Values are taken as written (m, s). A segment's seven cells all
/// empty mean untracked in that frame. The result holds the segments tracked in at least one
/// frame, in Segments() order, with `residual_m` NaN (the file does not carry it) and no marker
/// labels; `rate_hz` is the mean rate of the time column and `reference_frame` the first frame
/// in which every one of them is tracked (the default reference; 0 when there is none), since the
/// file does not say. The times are stored in `*time_s` when given. Throws InputError naming the
/// file, line and column for a wrong header, a non-number, a wrong cell count, a partly empty
/// pose, a quaternion off unit norm, or times that do not increase.
SegmentFrames ParseSegmentFramesCsv(const std::string& text, const std::string& path,
                                    std::vector<double>* time_s = nullptr);
/// ParseSegmentFramesCsv of the file's contents.
SegmentFrames ReadSegmentFramesCsv(const std::string& path, std::vector<double>* time_s = nullptr);

}  // namespace humsynth::synth
