#include "generate_command.h"

#include <cstdio>

namespace humsynth::app {

void RunGenerate(const synth::PerformerOptions& options, const std::string& dir,
                 std::ostream& out) {
  const synth::Performer performer = synth::GeneratePerformer(options);
  synth::WritePerformer(performer, dir);
  char line[256];
  std::snprintf(line, sizeof line,
                "generated '%s' (seed %llu): %d frames at %.6g Hz, %d markers on 15 segments, "
                "noise %.3g mm, artefact %.3g mm/rad, gaps %.3g\n",
                std::string(synth::PerformerMotionName(options.motion)).c_str(),
                static_cast<unsigned long long>(options.seed), options.frames, options.rate_hz,
                performer.markers.PointCount(), options.noise_mm, options.sta_mm_per_rad,
                options.gaps);
  out << line << "wrote " << dir << "/capture.c3d, capture.trc, markerset.json, truth.json, "
      << "truth_trajectory.csv\n";
}

}  // namespace humsynth::app
