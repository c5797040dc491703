#include "replay_command.h"

#include <humsynth/sim/replay.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/io/markers_csv.h>
#include <humsynth/synth/io/segments_csv.h>
#include <humsynth/synth/io/skeleton_json.h>
#include <humsynth/synth/io/trajectory_csv.h>
#include <humsynth/synth/model/trajectory.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace humsynth::app {
namespace {

void PrintRun(const sim::ReplayRun& run, double seconds, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line,
                "%s replay (root %s, gravity %s, step %.4g s): %zu frames, %d %s in %.2f s\n",
                sim::ReplayModeName(run.mode).c_str(), sim::RootModeName(run.root).c_str(),
                run.gravity ? "on" : "off", run.timestep_s, run.time_s.size(), run.steps,
                run.mode == sim::ReplayMode::kDynamic ? "steps" : "poses", seconds);
  out << line;
  std::snprintf(line, sizeof line, "  %-12s %10s %10s %10s %10s %8s\n", "chain/end", "pos rms mm",
                "pos p95 mm", "pos max mm", "rot rms °", "frames");
  out << line;
  auto row = [&](const std::string& name, const sim::TrackingSummary& s) {
    std::snprintf(line, sizeof line, "  %-12s %10.3f %10.3f %10.3f %10.3f %8d\n", name.c_str(),
                  1e3 * s.pos_rms_m, 1e3 * s.pos_p95_m, 1e3 * s.pos_max_m,
                  s.rot_rms_rad * 180.0 / M_PI, s.frames);
    out << line;
  };
  for (const auto& [name, summary] : run.chains) row(name, summary);
  for (const auto& [name, summary] : run.ends) row(name, summary);
  if (!run.markers.empty()) {
    const sim::MarkerSummary& m = run.marker_summary;
    std::snprintf(line, sizeof line, "  %-12s %10.3f %10.3f %10.3f %10s %8d\n", "markers",
                  1e3 * m.rms_m, 1e3 * m.p95_m, 1e3 * m.max_m, "", m.frames);
    out << line;
  }
}

// What the replay is asked to do, from the command's words.
struct ReplayPlan {
  sim::ReplayOptions replay;
  std::vector<sim::ReplayMode> modes;
};

ReplayPlan Plan(const ReplayCommandOptions& options) {
  ReplayPlan plan;
  sim::ReplayOptions& replay = plan.replay;
  replay.root = sim::ParseRootMode(options.root, "--root");
  if (options.gravity != "on" && options.gravity != "off") {
    throw InputError("--gravity: '" + options.gravity + "' is not on or off");
  }
  replay.gravity = options.gravity == "on";
  replay.timestep_s = options.timestep_s;
  replay.feed_forward = sim::ParseFeedForward(options.feed_forward, "--feed-forward");
  replay.max_feed_forward_rad = options.max_feed_forward_rad;
  replay.Validate();
  if (options.mode == "both") {
    plan.modes = {sim::ReplayMode::kKinematic, sim::ReplayMode::kDynamic};
  } else {
    plan.modes = {sim::ParseReplayMode(options.mode, "--mode")};
  }
  return plan;
}

}  // namespace

std::vector<std::string> ReplayMessages(const sim::ReplayRun& run) {
  const std::string replay = "replay " + sim::ReplayModeName(run.mode) + ": ";
  std::vector<std::string> lines;
  for (const std::string& note : run.notes) lines.push_back(replay + note);
  for (const auto& [warning, count] : run.divergence.warning_counts) {
    lines.push_back(replay + "MuJoCo warning " + warning + " raised " + std::to_string(count) +
                    " times");
  }
  for (const std::string& message : run.divergence.messages) {
    lines.push_back(replay + "MuJoCo: " + message);
  }
  if (run.divergence.diverged) {
    std::ostringstream time;  // a stream's six significant digits, as run.log prints times
    time << run.divergence.time_s;
    lines.push_back(replay + "DIVERGED at t = " + time.str() +
                    " s; the report covers the frames before it");
  }
  return lines;
}

std::vector<sim::ReplayRun> ReplayInMemory(const ReplayCommandOptions& options,
                                           const mjModel& model, synth::Trajectory trajectory,
                                           synth::SegmentFrames segments,
                                           sim::ReplayMarkers markers,
                                           const sim::ReplayFileNames& files, std::ostream& out,
                                           std::ostream& log) {
  ReplayPlan plan = Plan(options);
  const sim::Replayer replayer(model, std::move(trajectory), std::move(segments),
                               std::move(markers), files);
  std::vector<sim::ReplayRun> runs;
  for (sim::ReplayMode mode : plan.modes) {
    std::ostream& progress = options.progress_out ? *options.progress_out : log;
    if (options.progress) {
      const std::string name = sim::ReplayModeName(mode);
      plan.replay.progress = [&progress, name](double fraction) {
        char line[64];
        std::snprintf(line, sizeof line, "\rreplay %s: %3.0f%%", name.c_str(), 100 * fraction);
        progress << line << std::flush;
      };
    }
    const auto start = std::chrono::steady_clock::now();
    runs.push_back(replayer.Run(mode, plan.replay));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.progress) progress << "\r                         \r" << std::flush;
    for (const std::string& line : ReplayMessages(runs.back())) log << line << "\n";
    PrintRun(runs.back(), seconds, out);
  }
  sim::WriteTrackingFiles(options.dir, runs);
  out << "wrote " << options.dir << "/{tracking.csv,tracking.json}\n";
  return runs;
}

sim::ReplayFileNames RunFolderFiles(const std::filesystem::path& dir,
                                    const std::string& model_file) {
  sim::ReplayFileNames files;
  files.model = (dir / model_file).string();
  files.trajectory = (dir / "trajectory.csv").string();
  files.segments = (dir / "segments.csv").string();
  files.markers = (dir / "markers.csv").string();
  return files;
}

sim::ReplayMarkers ReadFolderMarkers(const std::filesystem::path& dir) {
  sim::ReplayMarkers markers;
  const std::filesystem::path csv = dir / "markers.csv";
  if (!std::filesystem::exists(csv)) return markers;
  markers.captured = synth::ReadMarkersCsv(csv.string());
  const std::filesystem::path skeleton = dir / "skeleton.json";
  std::vector<synth::SkeletonMarker> named;
  if (std::filesystem::exists(skeleton)) named = synth::ReadSkeleton(skeleton.string()).markers;
  // The file names each marker by its site; the skeleton says whose label that is.
  for (std::string& name : markers.captured.labels) {
    const auto it = std::find_if(named.begin(), named.end(), [&](const synth::SkeletonMarker& m) {
      return synth::MarkerColumnName(m) == name;
    });
    synth::SkeletonMarker marker;
    if (it != named.end()) {
      marker = *it;
    } else {
      marker.label = name;
      marker.site = "marker_" + name;
    }
    name = marker.label;
    markers.on_model.push_back(std::move(marker));
  }
  return markers;
}

std::vector<sim::ReplayRun> ReplayDir(const ReplayCommandOptions& options, std::ostream& out,
                                      std::ostream& log) {
  Plan(options);  // bad options are said before any file is read
  const sim::ReplayFileNames files = RunFolderFiles(options.dir);
  const sim::ModelPtr model = sim::LoadModelFromFile(files.model);
  for (const std::string& warning : sim::TakeMujocoWarnings()) log << "MuJoCo: " << warning << "\n";
  synth::SegmentFrames segments = synth::ReadSegmentFramesCsv(files.segments);
  sim::ReplayMarkers markers = ReadFolderMarkers(options.dir);
  return ReplayInMemory(options, *model, synth::ReadTrajectory(files.trajectory),
                        std::move(segments), std::move(markers), files, out, log);
}

void ThrowIfDiverged(const std::vector<sim::ReplayRun>& runs) {
  for (const sim::ReplayRun& run : runs) {
    if (run.divergence.diverged) {
      // The report is written; the status still tells a script the replay did not hold.
      throw std::runtime_error("the " + sim::ReplayModeName(run.mode) +
                               " replay diverged (see tracking.json's divergence)");
    }
  }
}

void RunReplay(const ReplayCommandOptions& options, std::ostream& out, std::ostream& log) {
  ThrowIfDiverged(ReplayDir(options, out, log));
}

}  // namespace humsynth::app
