#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/io/markers_csv.h>

#include <array>
#include <cmath>
#include <set>
#include <stdexcept>

#include "base/internal/text_format.h"
#include "io/internal/csv_reader.h"

namespace humsynth::synth {
namespace {

constexpr std::array<const char*, 3> kSuffixes = {"_x", "_y", "_z"};
constexpr const char* kSitePrefix = "marker_";

}  // namespace

std::string MarkerColumnName(const SkeletonMarker& marker) {
  const std::string prefix = kSitePrefix;
  const std::string& site = marker.site;
  if (site.size() > prefix.size() && site.compare(0, prefix.size(), prefix) == 0) {
    return site.substr(prefix.size());
  }
  return site;
}

std::string MarkersToCsv(const WorldMarkers& captured, const std::vector<SkeletonMarker>& markers) {
  std::vector<int> column_of;  // per marker, its index in `captured`, or -1
  std::set<std::string> names;
  std::string out = "time";
  for (const SkeletonMarker& m : markers) {
    const std::string name = MarkerColumnName(m);
    if (name.empty() || name.find(',') != std::string::npos || !names.insert(name).second) {
      throw std::invalid_argument("MarkersToCsv: marker '" + m.label + "' has the column name '" +
                                  name + "', empty, with a comma or another marker's");
    }
    for (const char* c : kSuffixes) out += "," + name + c;
    column_of.push_back(captured.find(m.label));
  }
  out += '\n';
  for (int f = 0; f < captured.FrameCount(); ++f) {
    // The time of segments.csv and trajectory.csv, frame / rate, so the files line up exactly.
    out += internal::FormatDouble(captured.rate_hz > 0 ? f / captured.rate_hz : f);
    for (int k : column_of) {
      if (k < 0 || !captured.Visible(f, k)) {
        out += ",,,";
        continue;
      }
      const Eigen::Vector3d& p = captured.position(f, k);
      for (double v : {p.x(), p.y(), p.z()}) internal::AppendCsvCell(out, v);
    }
    out += '\n';
  }
  return out;
}

void WriteMarkersCsv(const std::string& path, const WorldMarkers& captured,
                     const std::vector<SkeletonMarker>& markers) {
  WriteFileAtomically(path, MarkersToCsv(captured, markers));
}

WorldMarkers ParseMarkersCsv(const std::string& text, const std::string& path,
                             std::vector<double>* time_s) {
  internal::CsvReader csv(text, path);
  const std::vector<std::string>& header = csv.header();
  if (header[0] != "time") csv.FailHeader(1, "'time'");
  if ((header.size() - 1) % kSuffixes.size() != 0) {
    csv.FailHeader(static_cast<int>(header.size()) + 1, "three columns per marker (" +
                                                            std::to_string(header.size() - 1) +
                                                            " columns after 'time')");
  }
  WorldMarkers markers;
  const std::size_t count = (header.size() - 1) / kSuffixes.size();
  std::set<std::string> names;
  for (std::size_t m = 0; m < count; ++m) {
    const int first = 1 + static_cast<int>(m * kSuffixes.size());
    const std::string& name_x = header[first];
    if (name_x.size() <= 2 || name_x.compare(name_x.size() - 2, 2, "_x") != 0) {
      csv.FailHeader(first + 1, "'<marker>_x'");
    }
    const std::string name = name_x.substr(0, name_x.size() - 2);
    if (!names.insert(name).second) csv.FailHeader(first + 1, "each marker once");
    for (std::size_t k = 1; k < kSuffixes.size(); ++k) {
      if (header[first + k] != name + kSuffixes[k]) {
        csv.FailHeader(first + static_cast<int>(k) + 1, "'" + name + kSuffixes[k] + "'");
      }
    }
    markers.labels.push_back(name);
  }

  std::vector<double> times;
  std::vector<std::string_view> cells;
  while (csv.NextRow(cells)) {
    csv.Time(cells, times);
    for (std::size_t m = 0; m < count; ++m) {
      const int first = 1 + static_cast<int>(m * kSuffixes.size());
      int empty = 0;
      for (int k = 0; k < 3; ++k) empty += cells[first + k].empty();
      if (empty == 3) {
        markers.positions.push_back(Eigen::Vector3d::Constant(std::nan("")));
        continue;
      }
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) {
        if (cells[first + k].empty()) {
          throw InputError(csv.Where(first + k + 1) +
                           ": empty while other cells of this marker are not (all three or none)");
        }
        p[k] = csv.Number(cells[first + k], first + k + 1, false);
      }
      markers.positions.push_back(p);
    }
  }
  if (times.size() >= 2) {
    markers.rate_hz = static_cast<double>(times.size() - 1) / (times.back() - times.front());
  }
  if (time_s) *time_s = std::move(times);
  return markers;
}

WorldMarkers ReadMarkersCsv(const std::string& path, std::vector<double>* time_s) {
  return ParseMarkersCsv(ReadFileBytes(path), path, time_s);
}

}  // namespace humsynth::synth
