#include <humsynth/synth/model/body_model.h>

namespace humsynth::synth {

const std::vector<SegmentDef>& Segments() {
  static const std::vector<SegmentDef> segments = {
      {"pelvis", ""},
      {"thorax", "pelvis"},
      {"head", "thorax"},
      {"upper_arm_l", "thorax"},
      {"forearm_l", "upper_arm_l"},
      {"hand_l", "forearm_l"},
      {"upper_arm_r", "thorax"},
      {"forearm_r", "upper_arm_r"},
      {"hand_r", "forearm_r"},
      {"thigh_l", "pelvis"},
      {"shank_l", "thigh_l"},
      {"foot_l", "shank_l"},
      {"thigh_r", "pelvis"},
      {"shank_r", "thigh_r"},
      {"foot_r", "shank_r"},
  };
  return segments;
}

int SegmentIndex(std::string_view name) {
  const auto& segments = Segments();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (segments[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const std::vector<JointDef>& DefaultJoints() {
  using T = JointType;
  static const std::vector<JointDef> joints = {
      {"lumbar", T::kSpherical, "pelvis", "thorax"},
      {"neck", T::kSpherical, "thorax", "head"},
      {"shoulder_l", T::kSpherical, "thorax", "upper_arm_l"},
      {"elbow_l", T::kUniversal, "upper_arm_l", "forearm_l"},
      {"wrist_l", T::kRevolute, "forearm_l", "hand_l"},
      {"shoulder_r", T::kSpherical, "thorax", "upper_arm_r"},
      {"elbow_r", T::kUniversal, "upper_arm_r", "forearm_r"},
      {"wrist_r", T::kRevolute, "forearm_r", "hand_r"},
      {"hip_l", T::kSpherical, "pelvis", "thigh_l"},
      {"knee_l", T::kUniversal, "thigh_l", "shank_l"},
      {"ankle_l", T::kRevolute, "shank_l", "foot_l"},
      {"hip_r", T::kSpherical, "pelvis", "thigh_r"},
      {"knee_r", T::kUniversal, "thigh_r", "shank_r"},
      {"ankle_r", T::kRevolute, "shank_r", "foot_r"},
  };
  return joints;
}

}  // namespace humsynth::synth
