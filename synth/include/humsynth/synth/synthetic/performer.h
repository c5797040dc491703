#pragma once

/// A synthetic performer with a known skeleton: the paper's MATH-STR and MATH-NOISY-STR case
/// studies grown up, the built-in default input, and the ground truth every test compares with.
///
/// A randomly proportioned adult (height 1.55–1.95 m, each segment ±7 %) in the paper's topology
/// (PaperTopology(): the lumbar rigid, where the default synthesizes an S that stays still), its
/// elbow and knee T axes and wrist and ankle R axes tilted 3–12° away from the anatomical ideal,
/// moves with human-like joint motion; 4 markers ride on every segment. Optional white noise,
/// soft-tissue artefact (markers shifted in proportion to the angles of the joint above their
/// segment) and gaps in runs make it a real capture's stand-in.

#include <humsynth/synth/model/marker_capture.h>
#include <humsynth/synth/model/marker_set.h>
#include <humsynth/synth/model/segment_frames.h>
#include <humsynth/synth/model/skeleton.h>
#include <humsynth/synth/model/trajectory.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace humsynth::synth {

enum class PerformerMotion { kWalk, kArms, kLegs, kWander, kDance, kRom };

/// "walk", "arms", "legs", "wander", "dance", "rom".
std::string_view PerformerMotionName(PerformerMotion motion);
/// Inverse of PerformerMotionName; throws InputError naming `where`.
PerformerMotion ParsePerformerMotion(std::string_view name, std::string_view where);

struct PerformerOptions {
  PerformerMotion motion = PerformerMotion::kWalk;
  double noise_mm = 0.0;        ///< white noise, standard deviation per coordinate
  double sta_mm_per_rad = 0.0;  ///< soft-tissue artefact per radian of the proximal joint
  double gaps = 0.0;            ///< fraction of marker samples missing, in runs of 5–40 frames
  int frames = 600;
  double rate_hz = 120.0;
  std::uint64_t seed = 1;

  /// Throws InputError naming the option that is out of range.
  void Validate() const;
};

struct Performer {
  PerformerOptions options;
  Skeleton truth;               ///< joint centres and axes at the reference (frame 0), world
  Trajectory truth_trajectory;  ///< true root pose and hinge angles per frame
  MarkerCapture markers;        ///< world Z-up, metres; format "generated", up_axis 'z'
  MarkerSet marker_set;
  SegmentFrames true_segments;  ///< exact segment frames (no noise, artefact or gaps)
};

/// Deterministic for a given options.seed.
Performer GeneratePerformer(const PerformerOptions& options);

/// Writes capture.c3d (Intel float, mm), capture.trc (mm, Y up, as TRC files usually are),
/// markerset.json, truth.json (skeleton.json format) and truth_trajectory.csv into `dir`
/// (created if needed); each file appears whole or not at all.
void WritePerformer(const Performer& performer, const std::string& dir);

}  // namespace humsynth::synth
