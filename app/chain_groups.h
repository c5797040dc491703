#pragma once

/// Which tracking chain (sim::TrackingChains(): head, arm_l, arm_r, leg_l, leg_r) a joint or hinge
/// belongs to, so the report and the summary table can put joint errors beside tracking errors.

#include <string>
#include <vector>

namespace humsynth::app {

/// The chains in reading order.
inline const std::vector<std::string>& ChainOrder() {
  static const std::vector<std::string> order = {"head", "arm_l", "arm_r", "leg_l", "leg_r"};
  return order;
}

/// The chain of joint `joint` (names as in docs/file-formats.md), or of a hinge named `<joint>_k`:
/// neck and lumbar move the head (and trunk) chain; shoulder, elbow, wrist an arm; hip, knee, ankle
/// a leg. Empty for a name of neither.
inline std::string JointChain(const std::string& joint) {
  auto starts = [&joint](const char* prefix) { return joint.rfind(prefix, 0) == 0; };
  if (starts("neck") || starts("lumbar")) return "head";
  const bool left = joint.find("_l") != std::string::npos;
  const bool right = joint.find("_r") != std::string::npos;
  if (left == right) return "";
  const std::string side = left ? "_l" : "_r";
  if (starts("shoulder") || starts("elbow") || starts("wrist")) return "arm" + side;
  if (starts("hip") || starts("knee") || starts("ankle")) return "leg" + side;
  return "";
}

}  // namespace humsynth::app
