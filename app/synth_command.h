#pragma once

#include <humsynth/mjcf_export/avatar_mjcf.h>
#include <humsynth/synth/segment_frames.h>
#include <humsynth/synth/skeleton_synthesis.h>

#include <optional>
#include <ostream>
#include <string>

namespace humsynth::app {

struct CaptureOptions {
  std::string capture;
  std::string markerset;  ///< built-in name or file; empty: automatic
  std::string bvh_map;    ///< BVH joint mapping file; empty: the CMU names
  std::string up;         ///< x, y or z; empty: the format's convention
  std::optional<int> reference_frame;
};

/// Segment frames of any capture humsynth reads: marker clusters fitted for C3D and TRC, joints
/// taken directly for BVH. Messages go to `log`.
synth::SegmentFrames LoadSegmentFrames(const CaptureOptions& options, std::ostream& log);

struct SynthOptions {
  CaptureOptions capture;
  std::string topology;  ///< topology file; empty: the paper's
  synth::JointSynthesisOptions joint;
  std::string frame_selection = "all";
  int max_frames = 0;
  int repeats = 1;
  std::string output;
  mjcf::AvatarOptions avatar;  ///< --mass
  /// Also fit every tracked joint as rigid, R, T and S: topologies.json and a table.
  bool compare_topologies = false;
};

/// `humsynth synth`: writes skeleton.json, trajectory.csv, segments.csv, avatar.xml (the MJCF
/// avatar) and scene.xml (the avatar on a floor, for `mujoco-simulate`) into the output folder
/// and prints a per-joint summary to `out`; notes, each joint's uncertainty and what its motion
/// could not determine to `log`. With `compare_topologies` also topologies.json and its table.
void RunSynth(const SynthOptions& options, std::ostream& out, std::ostream& log);

}  // namespace humsynth::app
