#pragma once

/// The report's pictures of a run: the avatar posed as the trajectory says at a few moments, with
/// the captured segment frames drawn over it (capture against avatar), and a strip of frames as a
/// short animation. Rendered headless by OffscreenRenderer (target humsynth::sim_render).

#include <humsynth/sim/offscreen_renderer.h>
#include <humsynth/sim/replay.h>
#include <humsynth/synth/model/segment_frames.h>
#include <humsynth/synth/model/trajectory.h>

#include <string>
#include <vector>

namespace humsynth::sim {

struct PictureOptions {
  int moments = 4;       ///< evenly spaced pictures, first and last frame included
  int strip_frames = 8;  ///< evenly spaced frames side by side in the strip; 0: no strip
  /// The view, and the moments' size. The default camera is the avatar's own "track"
  /// (mjcf_export puts it on the pelvis, following the centre of mass); a model without it gets
  /// the free camera looking at the pelvis.
  RenderOptions view = DefaultView();
  int strip_frame_width = 200;  ///< one frame of the strip, pixels
  int strip_frame_height = 300;
  /// Each captured segment frame is drawn as an RGB triad (x red, y green, z blue) of this length
  /// and thickness, with a yellow sphere at its origin.
  double triad_length_m = 0.15;
  double triad_radius_m = 0.008;
  /// The avatar's opacity (the model's non-world geoms), so triads inside the body stay visible.
  float avatar_alpha = 0.45f;

  static RenderOptions DefaultView();
  /// Throws InputError naming the bad option.
  void Validate() const;
};

/// One picture and the words to put under it.
struct Picture {
  std::string name;     ///< a file stem: "moment_1" … "moment_N", "strip"
  std::string caption;  ///< e.g. "t = 1.20 s (frame 120 of 480): …"
  int frame = -1;       ///< the capture frame shown (-1 for the strip)
  Image image;
};

struct MotionPictures {
  /// False when no GL platform could be had: `pictures` is empty and `message` says why (the
  /// report then goes on without pictures).
  bool rendered = false;
  std::string message;
  std::vector<Picture> pictures;   ///< the moments, then the strip
  std::vector<std::string> notes;  ///< plain words, e.g. root frames bridged by the replay
};

/// The capture frames to show: `count` evenly spaced over `frame_count`, first and last
/// included, without repeats (fewer when the capture is shorter than `count`).
std::vector<int> EvenlySpacedFrames(int frame_count, int count);

/// Poses `model` (an avatar or a scene including one) frame by frame as the kinematic replay does
/// with the root driven (sim/replay.h), and renders the moments and the strip. The trajectory and
/// segments are bound as Replayer binds them and bad ones throw the same InputErrors (naming
/// `files`); bad options throw InputError. A missing GL platform is no exception (see `rendered`).
MotionPictures RenderMotionPictures(const mjModel& model, const synth::Trajectory& trajectory,
                                    const synth::SegmentFrames& segments,
                                    const PictureOptions& options = {},
                                    const ReplayFileNames& files = {});

}  // namespace humsynth::sim
