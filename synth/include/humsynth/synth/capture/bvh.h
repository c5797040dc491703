#pragma once

/// BVH (Biovision hierarchy) motion: a joint tree with offsets and per-joint channel orders, and
/// segment frames taken straight from its joints (no marker fit).

#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/segment_frames.h>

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

  double RateHz() const { return 1.0 / frame_time_s; }
  /// Index of the joint named `name`, or −1.
  int JointIndex(std::string_view name) const;
  /// world ← joint at `frame`, metres, in the file's axes. Throws std::invalid_argument for a
  /// frame or joint index outside the motion (a caller's mistake: indices come from code).
  DualQuaterniond JointPose(int frame, int joint) const;
};

/// Reads `path`. `metres_per_unit` scales lengths; 0 means guess from the skeleton's height (and
/// say so in notes). Throws InputError naming the file and line for malformed input, including
/// unknown channel names.
///
/// Joint poses (jointPose): T_world_joint = T_world_parent · Translation(offset) · C_1 · … · C_n,
/// the channels C_k in the joint's file order, each a translation along its axis or a
/// right-handed rotation by the value in degrees about its local axis (so "Zrotation Xrotation
/// Yrotation" is Rz·Rx·Ry). The guess picks, among metres, cm, mm, inches and the CMU ASF unit
/// (0.0254/0.45 m), the unit that makes the rest pose's tallest extent closest in ratio to 1.7 m.
/// Also rejects: CHANNELS counts outside 0..6 or disagreeing with the names on the line, missing
/// braces, value lines whose count differs from the channel count, a Frames count that differs
/// from the value lines present (checked against the text size before allocating), non-finite
/// numbers and a non-positive Frame Time.
BvhMotion ReadBvh(const std::string& path, double metres_per_unit = 0.0);
BvhMotion ParseBvh(std::string_view text, const std::string& path, double metres_per_unit = 0.0);

/// Which BVH joint moves each segment: pairs (segment name, joint name).
struct BvhMapping {
  std::vector<std::pair<std::string, std::string>> segment_joint;
};

/// The joint names of the CMU database's BVH conversion as in ../shared/mocap/cmu_bvh_131 (Hips,
/// LeftHip, LeftKnee, LeftShoulder, …): each segment maps to the joint at its proximal end whose
/// frame moves with it (thigh → LeftHip, shank → LeftKnee, foot → LeftAnkle, thorax → Chest2,
/// head → Head, upper arm → LeftShoulder, forearm → LeftElbow, hand → lhand, pelvis → Hips).
BvhMapping CmuBvhMapping();

/// A user mapping file: {"format": "humsynth.bvhmap/1", "segments": {"pelvis": "Hips", …}}.
/// Throws InputError naming the file and what is wrong.
BvhMapping ReadBvhMapping(const std::string& path);

/// Segment frames from the mapped joints: origin at the joint, axes world-aligned at
/// `reference_frame`, converted to the Z-up world from the file's `up` axis. Segments whose joint
/// is absent are left out with a message.
///
/// Per frame f: p_world = R_up·p_file(f), R_world_segment = R_up·R_file(f)·R_file(ref)⁻¹·R_up⁻¹
/// with R_up = UpAxisRotation(up); tracked = 1 and residual 0 in every frame. Throws InputError
/// for an unknown `up` or a reference frame outside the motion.
SegmentFrames SegmentFramesFromBvh(const BvhMotion& motion, const BvhMapping& mapping, char up,
                                   int reference_frame = 0);

}  // namespace humsynth::synth
