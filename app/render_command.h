#pragma once

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

namespace humsynth::app {

struct RenderCommandOptions {
  std::string dir;     ///< a run folder: avatar.xml (or scene.xml), trajectory.csv, segments.csv
  std::string output;  ///< where the PNGs go; empty: DIR/pictures
  int moments = 4;
  int strip_frames = 8;
  int width = 640;  ///< the moments' size; strip frames are 5/16 as wide, 5/8 as high
  int height = 480;
};

/// Adds the `render` command to `app`, filling `options`; it is left out of --help (a tool for
/// trying the report's pictures on their own). Returns the command, to test parsed().
CLI::App* AddRenderCommand(CLI::App& app, RenderCommandOptions& options);

/// `humsynth render DIR [-o OUT]`: poses DIR's avatar (in DIR/scene.xml's floor and lights when
/// the scene is there) at evenly spaced moments with the captured segment frames drawn over it,
/// writes OUT/moment_1.png … and OUT/strip.png, and prints each file with its caption to `out`.
/// Throws InputError for bad options or files, std::runtime_error when no GL context can be had.
void RunRender(const RenderCommandOptions& options, std::ostream& out, std::ostream& log);

}  // namespace humsynth::app
