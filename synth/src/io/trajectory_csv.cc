#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/io/trajectory_csv.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <set>

#include "io/internal/csv_reader.h"
#include "base/internal/text_format.h"

namespace humsynth::synth {
namespace {

constexpr std::array<const char*, 8> kFixedColumns = {"time",    "root_x",  "root_y",  "root_z",
                                                      "root_qw", "root_qx", "root_qy", "root_qz"};

}  // namespace

std::string TrajectoryToCsv(const Trajectory& t) {
  std::string out = "time,root_x,root_y,root_z,root_qw,root_qx,root_qy,root_qz";
  for (const std::string& hinge : t.hinges) out += "," + hinge;
  out += '\n';
  const std::size_t n = t.hinges.size();
  for (int f = 0; f < t.FrameCount(); ++f) {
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

Trajectory ParseTrajectory(const std::string& text, const std::string& path) {
  internal::CsvReader csv(text, path);
  const std::vector<std::string>& header = csv.header();
  for (std::size_t c = 0; c < kFixedColumns.size(); ++c) {
    if (c >= header.size() || header[c] != kFixedColumns[c]) {
      csv.FailHeader(static_cast<int>(c) + 1, std::string("'") + kFixedColumns[c] + "'");
    }
  }
  Trajectory t;
  std::set<std::string> seen;
  for (std::size_t c = kFixedColumns.size(); c < header.size(); ++c) {
    if (header[c].empty()) csv.FailHeader(static_cast<int>(c) + 1, "a hinge name");
    if (!seen.insert(header[c]).second) {
      csv.FailHeader(static_cast<int>(c) + 1, "a hinge name not used before");
    }
    t.hinges.push_back(header[c]);
  }
  const double nan = std::nan("");
  const DualQuaterniond unknown(Eigen::Quaterniond(nan, nan, nan, nan),
                                Eigen::Quaterniond(nan, nan, nan, nan));
  std::vector<std::string_view> cells;
  while (csv.NextRow(cells)) {
    csv.Time(cells, t.time_s);
    DualQuaterniond root;
    t.root.push_back(csv.Pose(cells, 1, root) ? root : unknown);
    for (std::size_t c = kFixedColumns.size(); c < cells.size(); ++c) {
      t.angles.push_back(csv.Number(cells[c], static_cast<int>(c) + 1, true));
    }
  }
  return t;
}

Trajectory ReadTrajectory(const std::string& path) {
  return ParseTrajectory(ReadFileBytes(path), path);
}

}  // namespace humsynth::synth
