#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/io/segments_csv.h>

#include <array>
#include <cmath>

#include "io/internal/csv_reader.h"
#include "base/internal/text_format.h"

namespace humsynth::synth {
namespace {

constexpr std::array<const char*, 7> kSuffixes = {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string SegmentFramesToCsv(const SegmentFrames& frames) {
  std::string out = "time";
  for (const SegmentDef& s : Segments()) {
    for (const char* c : {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}) out += "," + s.name + c;
  }
  out += '\n';
  for (int f = 0; f < frames.frame_count; ++f) {
    out += internal::FormatDouble(frames.rate_hz > 0 ? f / frames.rate_hz : f);
    for (const SegmentDef& s : Segments()) {
      const SegmentTrack* track = frames.find(s.name);
      if (!track || !track->tracked[f]) {
        out += ",,,,,,,";
        continue;
      }
      const Eigen::Vector3d p = track->pose[f].translation();
      const Eigen::Quaterniond& q = track->pose[f].rotation();
      for (double v : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()})
        internal::AppendCsvCell(out, v);
    }
    out += '\n';
  }
  return out;
}

void WriteSegmentFrames(const std::string& path, const SegmentFrames& frames) {
  WriteFileAtomically(path, SegmentFramesToCsv(frames));
}

SegmentFrames ParseSegmentFramesCsv(const std::string& text, const std::string& path,
                                    std::vector<double>* time_s) {
  internal::CsvReader csv(text, path);
  const std::vector<std::string>& header = csv.header();
  if (header[0] != "time") csv.FailHeader(1, "'time'");
  if ((header.size() - 1) % kSuffixes.size() != 0) {
    csv.FailHeader(static_cast<int>(header.size()) + 1, "seven columns per segment (" +
                                                            std::to_string(header.size() - 1) +
                                                            " columns after 'time')");
  }
  // Column group g holds Segments()[segment_of[g]].
  const std::size_t groups = (header.size() - 1) / kSuffixes.size();
  std::vector<int> segment_of(groups);
  std::vector<int> group_of(Segments().size(), -1);
  for (std::size_t g = 0; g < groups; ++g) {
    const int first = 1 + static_cast<int>(g * kSuffixes.size());
    const std::string& name_x = header[first];
    if (!EndsWith(name_x, "_x")) csv.FailHeader(first + 1, "'<segment>_x'");
    const std::string segment = name_x.substr(0, name_x.size() - 2);
    const int index = SegmentIndex(segment);
    if (index < 0) csv.FailHeader(first + 1, "a segment of docs/file-formats.md followed by _x");
    if (group_of[index] >= 0) csv.FailHeader(first + 1, "each segment once");
    for (std::size_t k = 0; k < kSuffixes.size(); ++k) {
      if (header[first + k] != segment + kSuffixes[k]) {
        csv.FailHeader(first + static_cast<int>(k) + 1, "'" + segment + kSuffixes[k] + "'");
      }
    }
    segment_of[g] = index;
    group_of[index] = static_cast<int>(g);
  }

  std::vector<double> times;
  std::vector<std::vector<DualQuaterniond>> poses(groups);
  std::vector<std::vector<std::uint8_t>> tracked(groups);
  std::vector<std::string_view> cells;
  while (csv.NextRow(cells)) {
    csv.Time(cells, times);
    for (std::size_t g = 0; g < groups; ++g) {
      DualQuaterniond pose;
      const bool known = csv.Pose(cells, 1 + static_cast<int>(g * kSuffixes.size()), pose);
      poses[g].push_back(known ? pose : DualQuaterniond::Identity());
      tracked[g].push_back(known ? 1 : 0);
    }
  }

  SegmentFrames frames;
  frames.source = path;
  frames.frame_count = static_cast<int>(times.size());
  if (times.size() >= 2) {
    frames.rate_hz = static_cast<double>(times.size() - 1) / (times.back() - times.front());
  }
  for (std::size_t s = 0; s < Segments().size(); ++s) {
    const int g = group_of[s];
    if (g < 0) continue;
    SegmentTrack track;
    track.name = Segments()[s].name;
    track.pose = std::move(poses[g]);
    track.tracked = std::move(tracked[g]);
    track.residual_m.assign(times.size(), std::nan(""));
    if (track.TrackedCount() == 0) {
      frames.messages.push_back(track.name + ": never tracked in " + path);
      continue;
    }
    frames.segments.push_back(std::move(track));
  }
  for (int f = 0; f < frames.frame_count; ++f) {
    bool all = !frames.segments.empty();
    for (const SegmentTrack& track : frames.segments) all = all && track.tracked[f];
    if (all) {
      frames.reference_frame = f;
      break;
    }
  }
  if (time_s) *time_s = std::move(times);
  return frames;
}

SegmentFrames ReadSegmentFramesCsv(const std::string& path, std::vector<double>* time_s) {
  return ParseSegmentFramesCsv(ReadFileBytes(path), path, time_s);
}

}  // namespace humsynth::synth
