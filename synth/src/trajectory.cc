#include <humsynth/synth/atomic_file.h>
#include <humsynth/synth/trajectory.h>

#include <cmath>
#include <cstdio>

namespace humsynth::synth {
namespace {

void Cell(std::string& out, double value) {
  out += ',';
  if (std::isnan(value)) return;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out += buffer;
}

}  // namespace

std::string TrajectoryToCsv(const Trajectory& t) {
  std::string out = "time,root_x,root_y,root_z,root_qw,root_qx,root_qy,root_qz";
  for (const std::string& hinge : t.hinges) out += "," + hinge;
  out += '\n';
  const std::size_t n = t.hinges.size();
  for (int f = 0; f < t.frameCount(); ++f) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", t.time_s[f]);
    out += buffer;
    const Eigen::Vector3d p = t.root[f].translation();
    const Eigen::Quaterniond& q = t.root[f].rotation();
    for (double v : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}) Cell(out, v);
    for (std::size_t h = 0; h < n; ++h) Cell(out, t.angles[f * n + h]);
    out += '\n';
  }
  return out;
}

void WriteTrajectory(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, TrajectoryToCsv(trajectory));
}

}  // namespace humsynth::synth
