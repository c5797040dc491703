#include <humsynth/synth/atomic_file.h>
#include <humsynth/synth/trajectory.h>

#include <cmath>
#include <cstdio>

#include "internal/text_format.h"

namespace humsynth::synth {
std::string TrajectoryToCsv(const Trajectory& t) {
  std::string out = "time,root_x,root_y,root_z,root_qw,root_qx,root_qy,root_qz";
  for (const std::string& hinge : t.hinges) out += "," + hinge;
  out += '\n';
  const std::size_t n = t.hinges.size();
  for (int f = 0; f < t.frameCount(); ++f) {
    out += internal::FormatDouble(t.time_s[f]);
    const Eigen::Vector3d p = t.root[f].translation();
    const Eigen::Quaterniond& q = t.root[f].rotation();
    for (double v : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()})
      internal::AppendCsvCell(out, v);
    for (std::size_t h = 0; h < n; ++h) internal::AppendCsvCell(out, t.angles[f * n + h]);
    out += '\n';
  }
  return out;
}

void WriteTrajectory(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, TrajectoryToCsv(trajectory));
}

}  // namespace humsynth::synth
