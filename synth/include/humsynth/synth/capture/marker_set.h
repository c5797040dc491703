#pragma once

/// Marker sets (`humsynth.markerset/1` in docs/file-formats.md): the built-in sets, marker-set
/// files, and the choice of a set for a capture.

#include <humsynth/synth/model/marker_capture.h>
#include <humsynth/synth/model/marker_set.h>

#include <string>
#include <utility>
#include <vector>

namespace humsynth::synth {

/// Vicon Plug-in Gait full body (LFHD … RTOE; pelvis by LASI RASI LPSI RPSI or SACR).
MarkerSet PluginGaitMarkerSet();
/// The CMU database's 41-marker set (pelvis by LFWT RFWT LBWT RBWT; shank LSHN; foot LMT5).
MarkerSet CmuMarkerSet();
/// Every built-in: plug-in-gait, cmu, and the files of the repository's markersets/ folder
/// (qualisys-gait, qtm-functional, opensim-gait2354, vicon-shoulder-arm, c3dorg-sample01),
/// compiled in.
std::vector<MarkerSet> BuiltinMarkerSets();

/// Parses a marker-set file; throws InputError naming the file and what is wrong (JSON syntax
/// with its byte offset, wrong format, unknown segment names, non-string labels).
MarkerSet ParseMarkerSet(const std::string& text, const std::string& path);
MarkerSet ReadMarkerSet(const std::string& path);
/// The marker-set file text of `set`.
std::string MarkerSetToJson(const MarkerSet& set);

/// How well `set` matches `capture`, 0 to 1: the F1 score of the fraction of the set's labels
/// present as markers and the fraction of the capture's labelled markers the set names.
double MarkerSetCoverage(const MarkerSet& set, const MarkerCapture& capture);

/// `choice` is a built-in name, a file path, or empty for automatic: a `markerset.json` beside
/// the capture if there is one, else the built-in that clearly matches the labels (coverage at
/// least 0.5 and 0.1 ahead of the next). Throws InputError saying what to pass when nothing
/// matches clearly.
MarkerSet ChooseMarkerSet(const std::string& choice, const MarkerCapture& capture);

}  // namespace humsynth::synth
