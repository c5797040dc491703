#pragma once

/// The hierarchical synthesis of the whole skeleton (the paper's Sect. IV-C): every joint of the
/// topology solved from its two segments' captured motion, chain by chain from the root, then the
/// joint trajectories of every capture frame.

#include <humsynth/synth/model/segment_frames.h>
#include <humsynth/synth/model/skeleton.h>
#include <humsynth/synth/model/topology.h>
#include <humsynth/synth/model/trajectory.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>
#include <humsynth/synth/synthesis/marker_ik.h>
#include <humsynth/synth/synthesis/skeleton_refinement.h>

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace humsynth::synth {

/// Which frames the structure is fitted to: all of them, `max_frames` evenly spaced, or
/// `max_frames` chosen greedily to spread the joint's rotations as far apart as possible (so a
/// long capture's quiet stretches cost nothing).
enum class FrameSelection { kAll, kEven, kInformative };

/// "all", "even", "informative": the words of --frames-used.
std::string_view FrameSelectionName(FrameSelection selection);
/// Inverse of FrameSelectionName; throws InputError naming `where` and the accepted words.
FrameSelection ParseFrameSelection(std::string_view name, std::string_view where);

/// Where the trajectory's angles come from: the whole-body fit on the markers (marker_ik.h), or
/// each joint's inverse kinematics on its two segments' captured frames (the paper's; the only
/// source for a capture without markers, such as BVH).
enum class AngleSource { kMarkers, kSegments };

/// "markers", "segments": the words of --angles.
std::string_view AngleSourceName(AngleSource source);
/// Inverse of AngleSourceName; throws InputError naming `where` and the accepted words.
AngleSource ParseAngleSource(std::string_view name, std::string_view where);

struct SynthesisOptions {
  JointSynthesisOptions joint;
  Topology topology;
  /// Which frames the structure is fitted to (default all). Angles of every frame follow by
  /// inverse kinematics on the fitted structure.
  FrameSelection frame_selection = FrameSelection::kAll;
  int max_frames = 0;
  /// The paper's repeated synthesis (end of Sect. IV-C): fit the structure on `repeats`
  /// interleaved subsets of the selected frames and average the solutions; the spread between
  /// them is reported.
  int repeats = 1;
  /// After the per-joint synthesis, refine the whole skeleton on the captured markers
  /// (skeleton_refinement.h) when it has any: every joint's structure and every marker's place
  /// fitted at once, on `refine_frames` well-spread frames. false keeps the paper's synthesis as
  /// it is.
  bool refine = true;
  int refine_frames = RefinementOptions{}.frames;
  /// The trajectory's angles; kMarkers falls back to kSegments when the skeleton carries no
  /// markers.
  AngleSource angles = AngleSource::kMarkers;
  MarkerIkOptions marker_fit;

  /// Throws InputError naming the bad option.
  void Validate() const;
};

struct SynthesisResult {
  Skeleton skeleton;
  Trajectory trajectory;
  /// One per joint in skeleton.joints: the per-joint synthesis as it solved each joint, before
  /// any refinement (the skeleton's joints and the trajectory are the refined ones).
  std::vector<JointSolution> solutions;
  /// The whole-body marker fit that gave the trajectory, when it did (its own trajectory moved
  /// into `trajectory`).
  std::optional<MarkerIkResult> marker_fit;
  /// Plain words: joints left out and why, frames interpolated, what refinement moved.
  std::vector<std::string> messages;
  double seconds = 0.0;
};

/// Solves every joint whose two segments are tracked and whose parent segment is in the skeleton
/// (the pelvis is the root; chains whose segments are missing are left out with a message, never
/// invented). The trajectory covers every capture frame: angles where the joint's segments were
/// tracked, linear interpolation across gaps (counted in the messages), the root pose NaN where
/// the pelvis is untracked. With SynthesisOptions::refine and markers on the skeleton, the
/// skeleton is refined on them and every frame's angles are found again on the refined
/// structure. Throws InputError when the pelvis is not tracked at all.
SynthesisResult SynthesizeSkeleton(const SegmentFrames& frames,
                                   const SynthesisOptions& options = {});

}  // namespace humsynth::synth
