#include "run_command.h"

#include <humsynth/sim/image.h>
#include <humsynth/sim/motion_pictures.h>
#include <humsynth/synth/base/atomic_file.h>

#include <chrono>
#include <cstdint>
#include <exception>
#include <sstream>
#include <vector>

#include "staging_folder.h"

namespace humsynth::app {
namespace fs = std::filesystem;

namespace {

// The stage lines a person watches on a terminal; silent otherwise.
class Progress {
 public:
  Progress(bool on, std::ostream& err) : on_(on), err_(err) {}
  void Stage(int k, const std::string& what) {
    if (on_) err_ << "[" << k << "/" << kStages << "] " << what << "\n" << std::flush;
  }

 private:
  static constexpr int kStages = 5;
  bool on_;
  std::ostream& err_;
};

// The messages of the stages a reader of report.html should see: what was left out, bridged or
// could not be determined, and anything MuJoCo said.
std::vector<std::string> NotesOf(const std::string& log) {
  std::vector<std::string> notes;
  std::istringstream lines(log);
  std::string line;
  for (const char* prefix :
       {"note: ", "segments: ", "synthesis: ", "observability: ", "replay ", "MuJoCo: "}) {
    lines.clear();
    lines.seekg(0);
    while (std::getline(lines, line)) {
      if (line.rfind(prefix, 0) == 0) notes.push_back(line);
    }
  }
  return notes;
}

// The report's pictures: the avatar in its scene at a few moments and a strip of frames, the
// captured segment frames drawn over it. Pictures are a view, not a result: a machine without GL
// or a drawing that fails gets a note in the report, and the run goes on.
std::vector<ReportPicture> Pictures(const fs::path& folder, const SynthRun& synthesized,
                                    std::ostream& log) {
  sim::ReplayFileNames files;
  files.model = (folder / "scene.xml").string();
  files.trajectory = (folder / "trajectory.csv").string();
  files.segments = (folder / "segments.csv").string();
  std::vector<ReportPicture> pictures;
  try {
    const sim::ModelPtr model = sim::LoadModelFromFile(files.model);
    const sim::MotionPictures drawn = sim::RenderMotionPictures(
        *model, synthesized.result.trajectory, synthesized.frames, sim::PictureOptions{}, files);
    for (const std::string& note : drawn.notes) log << "render: " << note << "\n";
    if (!drawn.rendered) {
      log << "note: no pictures in the report: " << drawn.message << "\n";
      return {};
    }
    for (const sim::Picture& picture : drawn.pictures) {
      const std::vector<std::uint8_t> png = sim::EncodePng(picture.image);
      pictures.push_back({picture.caption, picture.caption, std::string(png.begin(), png.end())});
    }
  } catch (const std::exception& e) {
    log << "note: no pictures in the report: " << e.what() << "\n";
    return {};
  }
  return pictures;
}

}  // namespace

RunSummary RunIntoFolder(const RunOptions& options, const fs::path& folder, std::ostream& err) {
  const auto start = std::chrono::steady_clock::now();
  Progress progress(options.progress, err);
  std::ostringstream log;  // run.log: every stage's table and messages, in order
  try {
    SynthOptions synth = options.synth;
    synth.output = folder.string();
    const std::string name =
        synth.capture.display_path.empty() ? synth.capture.capture : synth.capture.display_path;
    progress.Stage(1, "reading " + name + ", fitting segment frames, synthesizing the skeleton");
    const SynthRun synthesized = RunSynth(synth, log, log);

    ReplayCommandOptions replay = options.replay;
    replay.dir = folder.string();
    replay.progress = options.progress;
    replay.progress_out = &err;
    progress.Stage(2, "replaying on the avatar in MuJoCo (" + replay.mode + ")");
    const std::vector<sim::ReplayRun> runs = ReplayDir(replay, log, log);

    progress.Stage(3, "drawing the avatar at a few moments (offscreen)");
    std::vector<ReportPicture> pictures = Pictures(folder, synthesized, log);

    progress.Stage(4, "writing report.html");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const RunSummary summary = SummarizeRun(name, synthesized.result.skeleton, runs, seconds);
    RunReportInput report;
    report.facts = &synthesized.facts;
    report.skeleton = &synthesized.result.skeleton;
    report.trajectory = &synthesized.result.trajectory;
    report.runs = &runs;
    report.summary = &summary;
    report.notes = NotesOf(log.str());
    report.pictures = std::move(pictures);
    synth::WriteFileAtomically((folder / "report.html").string(), RunReportHtml(report));
    synth::WriteFileAtomically((folder / "run.json").string(), RunSummaryJson(summary));
    log << RunSummaryTable(summary);
    synth::WriteFileAtomically((folder / "run.log").string(), log.str());
    progress.Stage(5, "done");
    return summary;
  } catch (...) {
    // The folder is about to vanish with its run.log: the messages are the user's clue.
    err << log.str() << std::flush;
    throw;
  }
}

void PrintWhereToLook(const std::string& dir, std::ostream& out) {
  out << "report:  " << dir << "/report.html   (open it in a browser)\n"
      << "avatar:  mujoco-simulate " << dir << "/scene.xml\n"
      << "details: " << dir << "/run.log, skeleton.json, tracking.json\n";
}

RunSummary RunCapture(const RunOptions& options, std::ostream& out, std::ostream& err) {
  StagingFolder staging(options.output, options.force);
  RunSummary summary = RunIntoFolder(options, staging.path(), err);
  staging.Commit();
  out << RunSummaryTable(summary);
  PrintWhereToLook(staging.target().string(), out);
  if (summary.status == RunStatus::kDiverged) {
    throw std::runtime_error("a replay diverged: " + staging.target().string() +
                             "/report.html and tracking.json say where; try --timestep 0.001 or "
                             "--feed-forward velocity");
  }
  return summary;
}

}  // namespace humsynth::app
