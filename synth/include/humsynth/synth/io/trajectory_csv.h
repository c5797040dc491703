#pragma once

/// trajectory.csv (docs/file-formats.md): a Trajectory as a file, written and read.

#include <humsynth/synth/model/trajectory.h>

#include <string>

namespace humsynth::synth {

/// trajectory.csv text: header
/// `time,root_x,root_y,root_z,root_qw,root_qx,root_qy,root_qz,<hinges>`, 17 significant digits, NaN
/// written as an empty cell.
std::string TrajectoryToCsv(const Trajectory& trajectory);
/// TrajectoryToCsv written atomically.
void WriteTrajectory(const std::string& path, const Trajectory& trajectory);

/// Parses trajectory.csv text; `path` names it in messages. Values are taken as written (m, rad,
/// s). A row whose seven root cells are all empty has an unknown root (every coefficient NaN);
/// an empty hinge cell is NaN. Throws InputError naming the file, line and column for a wrong
/// header (the eight root columns, then unique non-empty hinge names), a non-number, a wrong cell
/// count, a partly empty root, a quaternion off unit norm, or times that do not increase.
Trajectory ParseTrajectory(const std::string& text, const std::string& path);
/// ParseTrajectory of the file's contents.
Trajectory ReadTrajectory(const std::string& path);

}  // namespace humsynth::synth
