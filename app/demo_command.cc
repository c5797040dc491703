#include "demo_command.h"

#include <sstream>
#include <stdexcept>

#include "generate_command.h"
#include "staging_folder.h"

namespace humsynth::app {

RunSummary RunDemo(const DemoOptions& options, std::ostream& out, std::ostream& err) {
  options.performer.Validate();
  // A demo replaces its earlier output, including the performer an older setup.sh generated there.
  StagingFolder staging(options.run.output, /*replace=*/true, {"run.json", "truth.json"});
  const std::string performer_dir = (staging.path() / "performer").string();
  if (options.run.progress)
    err << "generating a performer into " << options.run.output << "/performer\n";
  std::ostringstream generated;
  RunGenerate(options.performer, performer_dir, generated);

  RunOptions run = options.run;
  run.synth.capture.capture = performer_dir + "/capture.c3d";
  run.synth.capture.display_path = options.run.output + "/performer/capture.c3d";
  const RunSummary summary = RunIntoFolder(run, staging.path(), err);
  staging.Commit();
  // The generator named the staging folder; the user sees the folder it became.
  std::string said = generated.str();
  const std::string staged = staging.path().string();
  for (std::size_t at = said.find(staged); at != std::string::npos; at = said.find(staged, at)) {
    said.replace(at, staged.size(), staging.target().string());
  }
  out << said << RunSummaryTable(summary);
  PrintWhereToLook(staging.target().string(), out);
  if (summary.status == RunStatus::kDiverged) {
    throw std::runtime_error("the demo's replay diverged: see " + staging.target().string() +
                             "/report.html");
  }
  return summary;
}

}  // namespace humsynth::app
