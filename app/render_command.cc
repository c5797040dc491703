#include "render_command.h"

#include <humsynth/sim/motion_pictures.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/io/segments_csv.h>
#include <humsynth/synth/io/trajectory_csv.h>
#include <humsynth/synth/model/trajectory.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "replay_command.h"

namespace humsynth::app {

CLI::App* AddRenderCommand(CLI::App& app, RenderCommandOptions& options) {
  CLI::App* command = app.add_subcommand(
      "render",
      "pictures of DIR's avatar posed at a few moments, with the captured segment frames");
  command->group("");  // hidden from --help
  command->add_option("dir", options.dir, "a folder with avatar.xml, trajectory.csv, segments.csv")
      ->required();
  command->add_option("-o,--output", options.output, "where the PNGs go (default: DIR/pictures)");
  command->add_option("--moments", options.moments, "how many moments")->capture_default_str();
  command->add_option("--strip", options.strip_frames, "frames in the strip (0: none)")
      ->capture_default_str();
  command->add_option("--width", options.width, "picture width, pixels")->capture_default_str();
  command->add_option("--height", options.height, "picture height, pixels")->capture_default_str();
  return command;
}

void RunRender(const RenderCommandOptions& options, std::ostream& out, std::ostream& log) {
  const std::filesystem::path dir(options.dir);
  // The scene adds floor, lights and sky around the same avatar; its include is resolved from
  // the file's folder, so it is loaded from disk.
  const bool scene = std::filesystem::exists(dir / "scene.xml");
  const sim::ReplayFileNames files = RunFolderFiles(dir, scene ? "scene.xml" : "avatar.xml");

  sim::PictureOptions pictures;
  pictures.moments = options.moments;
  pictures.strip_frames = options.strip_frames;
  pictures.view.width = options.width;
  pictures.view.height = options.height;
  // Strip frames in portrait, a standing body's shape: 200x300 for 640x480.
  pictures.strip_frame_width = std::max(1, options.width * 5 / 16);
  pictures.strip_frame_height = std::max(1, options.height * 5 / 8);
  pictures.Validate();

  const sim::ModelPtr model = sim::LoadModelFromFile(files.model);
  for (const std::string& warning : sim::TakeMujocoWarnings()) log << "MuJoCo: " << warning << "\n";
  const auto start = std::chrono::steady_clock::now();
  const sim::MotionPictures result =
      sim::RenderMotionPictures(*model, synth::ReadTrajectory(files.trajectory),
                                synth::ReadSegmentFramesCsv(files.segments), pictures, files);
  for (const std::string& note : result.notes) log << "render: " << note << "\n";
  if (!result.rendered) throw std::runtime_error("render: no pictures: " + result.message);

  const std::filesystem::path output =
      options.output.empty() ? dir / "pictures" : std::filesystem::path(options.output);
  std::filesystem::create_directories(output);
  for (const sim::Picture& picture : result.pictures) {
    const std::string path = (output / (picture.name + ".png")).string();
    sim::WritePng(path, picture.image);
    out << path << " (" << picture.image.width << "x" << picture.image.height
        << "): " << picture.caption << "\n";
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char line[96];
  std::snprintf(line, sizeof line, "render: %zu pictures in %.2f s\n", result.pictures.size(),
                seconds);
  log << line;
}

}  // namespace humsynth::app
