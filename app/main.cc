// humsynth: the command-line program, a thin layer over the synth, mjcf_export and sim libraries.

#include <humsynth/synth/input_error.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "self_check.h"

#ifndef HUMSYNTH_VERSION
#error "HUMSYNTH_VERSION must be defined by the build"
#endif

int main(int argc, char** argv) {
  CLI::App app{"humsynth: turn motion capture of a person into a humanoid MuJoCo can run"};
  app.set_version_flag("--version", std::string("humsynth ") + HUMSYNTH_VERSION);
  app.require_subcommand(0, 1);

  CLI::App* self_check = app.add_subcommand(
      "self-check", "compose the paper's joints as dual quaternions and check them against MuJoCo");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 returns 0 for --help/--version and its own code for usage errors; usage errors are 2.
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }

  try {
    if (self_check->parsed()) return humsynth::app::RunSelfCheck(std::cout);
    std::cout << app.help();
    return 0;
  } catch (const humsynth::InputError& e) {
    std::cerr << "humsynth: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "humsynth: " << e.what() << "\n";
    return 1;
  }
}
