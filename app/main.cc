// humsynth: the command-line program, a thin layer over the synth, mjcf_export and sim libraries.

#include <humsynth/synth/input_error.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "generate_command.h"
#include "inspect_command.h"
#include "render_command.h"
#include "replay_command.h"
#include "self_check.h"
#include "synth_command.h"

#ifndef HUMSYNTH_VERSION
#error "HUMSYNTH_VERSION must be defined by the build"
#endif

namespace {

// Exit statuses (DESIGN.md): 0 success, 2 bad input or usage, 1 anything else.
constexpr int kBadInput = 2;
constexpr int kFailure = 1;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"humsynth: turn motion capture of a person into a humanoid MuJoCo can run"};
  app.set_version_flag("--version", std::string("humsynth ") + HUMSYNTH_VERSION);
  app.require_subcommand(0, 1);

  CLI::App* self_check = app.add_subcommand(
      "self-check", "compose the paper's joints as dual quaternions and check them against MuJoCo");

  humsynth::app::InspectOptions inspect;
  CLI::App* inspect_cmd = app.add_subcommand(
      "inspect", "what a capture file holds: format, frames, rate, labels, gaps");
  inspect_cmd->add_option("capture", inspect.capture, "a .c3d, .trc or .bvh file")->required();
  inspect_cmd->add_flag("--json", inspect.json, "print a JSON object instead of text");
  inspect_cmd
      ->add_option("--frame", inspect.frame,
                   "with --json: the frame (from 0) whose marker positions are listed")
      ->check(CLI::NonNegativeNumber);
  inspect_cmd->add_flag("--segments", inspect.segments,
                        "also fit the segment frames and list the segments the markers track");
  inspect_cmd->add_option("--markerset", inspect.markerset,
                          "with --segments: plug-in-gait, cmu, another built-in name or a "
                          "humsynth.markerset/1 file (default: automatic)");
  inspect_cmd->add_option("--up", inspect.up, "with --segments: the capture's up axis")
      ->check(CLI::IsMember({"x", "y", "z"}));

  humsynth::synth::PerformerOptions generate;
  std::string generate_dir;
  std::string motion = "walk";
  CLI::App* generate_cmd = app.add_subcommand(
      "generate",
      "write a synthetic performer with a known skeleton (C3D, TRC, marker set, truth)");
  generate_cmd->add_option("--motion", motion, "walk, arms, legs, wander, dance or rom")
      ->capture_default_str();
  generate_cmd->add_option("--noise", generate.noise_mm, "marker noise, mm (standard deviation)")
      ->capture_default_str();
  generate_cmd
      ->add_option("--sta", generate.sta_mm_per_rad,
                   "soft-tissue artefact, mm per radian of the joint above each segment")
      ->capture_default_str();
  generate_cmd->add_option("--gaps", generate.gaps, "fraction of marker samples missing, in runs")
      ->capture_default_str();
  generate_cmd->add_option("--frames", generate.frames, "number of frames")->capture_default_str();
  generate_cmd->add_option("--rate", generate.rate_hz, "frame rate, Hz")->capture_default_str();
  generate_cmd->add_option("--seed", generate.seed, "random seed: same seed, same performer")
      ->capture_default_str();
  generate_cmd->add_option("-o,--output", generate_dir, "output folder")->required();

  humsynth::app::SynthOptions synth;
  int reference_frame = -1;
  CLI::App* synth_cmd = app.add_subcommand(
      "synth", "synthesize the skeleton and joint trajectories of a capture (the paper's method)");
  synth_cmd->add_option("capture", synth.capture.capture, "a .c3d, .trc or .bvh file")->required();
  synth_cmd->add_option("--markerset", synth.capture.markerset,
                        "plug-in-gait, cmu, another built-in name or a humsynth.markerset/1 file "
                        "(default: markerset.json beside the capture, else automatic)");
  synth_cmd->add_option("--bvh-map", synth.capture.bvh_map,
                        "for BVH: a humsynth.bvhmap/1 file (default: the CMU joint names)");
  synth_cmd
      ->add_option("--up", synth.capture.up,
                   "the capture's up axis (default: z for C3D, y "
                   "for TRC and BVH)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  synth_cmd
      ->add_option("--reference-frame", reference_frame,
                   "the reference configuration (default: the first frame in which every "
                   "segment is tracked)")
      ->check(CLI::NonNegativeNumber);
  synth_cmd->add_option("--topology", synth.topology,
                        "a humsynth.topology/1 file setting joint types (R, T, S, rigid)");
  synth_cmd
      ->add_option("--translation-scale", synth.joint.translation_scale_m,
                   "weigh the translation part of the error by 1/L metres (0: the paper's "
                   "metric)")
      ->capture_default_str();
  synth_cmd->add_option("--loss", synth.joint.loss, "none, huber or cauchy")->capture_default_str();
  synth_cmd->add_option("--loss-scale", synth.joint.loss_scale, "where the robust loss starts")
      ->capture_default_str();
  synth_cmd
      ->add_option("--frames-used", synth.frame_selection,
                   "frames the structure is fitted to: all, even or informative "
                   "(with --max-frames)")
      ->capture_default_str();
  synth_cmd
      ->add_option("--max-frames", synth.max_frames,
                   "with --frames-used even|informative: how many")
      ->capture_default_str();
  synth_cmd
      ->add_option("--repeats", synth.repeats,
                   "the paper's repeated synthesis: average over N interleaved subsets")
      ->capture_default_str();
  synth_cmd->add_flag("--compare-topologies", synth.compare_topologies,
                      "also fit every tracked joint as rigid, R, T and S and compare their errors "
                      "(topologies.json)");
  synth_cmd
      ->add_option("--mass", synth.avatar.mass_kg,
                   "the performer's body mass, kg: the avatar's segment masses (de Leva 1996)")
      ->capture_default_str();
  synth_cmd->add_option("-o,--output", synth.output, "output folder")->required();

  humsynth::app::ReplayCommandOptions replay;
  CLI::App* replay_cmd = app.add_subcommand(
      "replay",
      "replay DIR's trajectory on its avatar in MuJoCo and measure how closely it follows the "
      "capture (tracking.csv, tracking.json)");
  replay_cmd
      ->add_option("dir", replay.dir, "a folder with avatar.xml, trajectory.csv, segments.csv")
      ->required();
  replay_cmd
      ->add_option("--root", replay.root,
                   "fixed: pelvis held, poses compared in its frame; driven: pelvis follows the "
                   "captured root")
      ->check(CLI::IsMember({"fixed", "driven"}))
      ->capture_default_str();
  replay_cmd
      ->add_option("--mode", replay.mode,
                   "kinematic: set the angles, kinematics only; dynamic: step the physics under "
                   "position control; both")
      ->check(CLI::IsMember({"kinematic", "dynamic", "both"}))
      ->capture_default_str();
  replay_cmd->add_option("--gravity", replay.gravity, "on or off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  replay_cmd->add_option("--timestep", replay.timestep_s,
                         "simulation step, s (default: the avatar's own)");
  replay_cmd
      ->add_option("--feed-forward", replay.feed_forward,
                   "what the servos get besides the target angle: none, velocity (damping "
                   "compensation) or inverse (also the inverse-dynamics torques)")
      ->check(CLI::IsMember({"none", "velocity", "inverse"}))
      ->capture_default_str();

  humsynth::app::RenderCommandOptions render;
  CLI::App* render_cmd = humsynth::app::AddRenderCommand(app, render);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 returns 0 for --help/--version and its own code for usage errors; usage errors are 2.
    const int status = app.exit(e);
    return status == 0 ? 0 : kBadInput;
  }

  try {
    if (self_check->parsed()) return humsynth::app::RunSelfCheck(std::cout);
    if (inspect_cmd->parsed()) {
      humsynth::app::RunInspect(inspect, std::cout);
      return 0;
    }
    if (synth_cmd->parsed()) {
      if (reference_frame >= 0) synth.capture.reference_frame = reference_frame;
      humsynth::app::RunSynth(synth, std::cout, std::cerr);
      return 0;
    }
    if (replay_cmd->parsed()) {
      replay.progress = isatty(STDERR_FILENO) != 0;
      humsynth::app::RunReplay(replay, std::cout, std::cerr);
      return 0;
    }
    if (render_cmd->parsed()) {
      humsynth::app::RunRender(render, std::cout, std::cerr);
      return 0;
    }
    if (generate_cmd->parsed()) {
      generate.motion = humsynth::synth::ParsePerformerMotion(motion, "--motion");
      humsynth::app::RunGenerate(generate, generate_dir, std::cout);
      return 0;
    }
    std::cout << app.help();
    return 0;
  } catch (const humsynth::InputError& e) {
    std::cerr << "humsynth: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "humsynth: " << e.what() << "\n";
    return kFailure;
  }
}
