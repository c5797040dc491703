#pragma once

/// markers.csv (docs/file-formats.md): the captured markers a run writes beside segments.csv, the
/// ones the replay's marker error compares the avatar's marker sites with, so that `humsynth
/// replay DIR` measures it from the folder's files alone.

#include <humsynth/synth/model/skeleton.h>
#include <humsynth/synth/model/world_markers.h>

#include <string>
#include <vector>

namespace humsynth::synth {

/// A marker's name in markers.csv: its avatar site without the `marker_` prefix (the site itself
/// when it has none), so the columns are valid names whatever the capture's labels hold.
std::string MarkerColumnName(const SkeletonMarker& marker);

/// markers.csv text: `time` then `<name>_x,<name>_y,<name>_z` for each of `markers` (the
/// skeleton's, in its order; <name> by MarkerColumnName), metres in the Z-up world, one row per
/// frame of `captured`, empty cells where the marker is missing (or `captured` lacks its label).
/// Throws std::invalid_argument when two markers share a name.
std::string MarkersToCsv(const WorldMarkers& captured, const std::vector<SkeletonMarker>& markers);
/// MarkersToCsv written atomically.
void WriteMarkersCsv(const std::string& path, const WorldMarkers& captured,
                     const std::vector<SkeletonMarker>& markers);

/// Parses markers.csv text; `path` names it in messages. The result's labels are the file's
/// names (the avatar's sites without `marker_`), in the file's order; `rate_hz` is the mean rate
/// of the time column, whose values are stored in `*time_s` when given. A marker's three cells
/// all empty mean it is missing in that frame (NaN). Throws InputError naming the file, line and
/// column for a header that is not `time` and three columns `<name>_x,_y,_z` per marker (each
/// name once), a non-number, a wrong cell count, a partly empty position, or times that do not
/// increase.
WorldMarkers ParseMarkersCsv(const std::string& text, const std::string& path,
                             std::vector<double>* time_s = nullptr);
/// ParseMarkersCsv of the file's contents.
WorldMarkers ReadMarkersCsv(const std::string& path, std::vector<double>* time_s = nullptr);

}  // namespace humsynth::synth
