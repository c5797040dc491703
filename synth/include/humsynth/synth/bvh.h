#pragma once

/// BVH (Biovision hierarchy) motion: a joint tree with offsets and per-joint channel orders, and
/// segment frames taken straight from its joints (no marker fit).

#include <humsynth/synth/dual_quaternion.h>
#include <humsynth/synth/segment_frames.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace humsynth::synth {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

struct BvhJoint {
  std::string name;  ///< "End Site" joints are named `<parent>_end`
  int parent = -1;   ///< index into BvhMotion::joints, −1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< metres, in the parent's frame
  std::vector<BvhChannel> channels;                  ///< in file order
  int first_channel = 0;  ///< index of channels[0] within a frame's values
  bool end_site = false;
};

struct BvhMotion {
  std::string path;
  std::vector<BvhJoint> joints;  ///< parents before children
  int frame_count = 0;
  double frame_time_s = 0.0;
  int channel_count = 0;
  double metres_per_unit = 1.0;  ///< the length scale applied to offsets and positions
  /// Frame-major channel values as in the file: rotations in degrees, positions in file units.
  std::vector<double> values;
  std::vector<std::string> notes;

  double rateHz() const { return 1.0 / frame_time_s; }
  /// Index of the joint named `name`, or −1.
  int jointIndex(std::string_view name) const;
  /// world ← joint at `frame`, metres, in the file's axes.
  DualQuaterniond jointPose(int frame, int joint) const;
};

/// Reads `path`. `metres_per_unit` scales lengths; 0 means guess from the skeleton's height (and
/// say so in notes). Throws InputError naming the file and line for malformed input, including
/// unknown channel names.
BvhMotion ReadBvh(const std::string& path, double metres_per_unit = 0.0);
BvhMotion ParseBvh(std::string_view text, const std::string& path, double metres_per_unit = 0.0);

/// Which BVH joint moves each segment: pairs (segment name, joint name).
struct BvhMapping {
  std::vector<std::pair<std::string, std::string>> segment_joint;
};

/// The joint names of the CMU database's BVH conversion (Hips, LeftUpLeg, LeftArm, …).
BvhMapping CmuBvhMapping();

/// A user mapping file: {"format": "humsynth.bvhmap/1", "segments": {"pelvis": "Hips", …}}.
/// Throws InputError naming the file and what is wrong.
BvhMapping ReadBvhMapping(const std::string& path);

/// Segment frames from the mapped joints: origin at the joint, axes world-aligned at
/// `reference_frame`, converted to the Z-up world from the file's `up` axis. Segments whose joint
/// is absent are left out with a message.
SegmentFrames SegmentFramesFromBvh(const BvhMotion& motion, const BvhMapping& mapping, char up,
                                   int reference_frame = 0);

}  // namespace humsynth::synth
