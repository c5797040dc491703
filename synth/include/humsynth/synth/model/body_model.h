#pragma once

/// The body of docs/file-formats.md: its 15 segments, their tree, and the default joints.

#include <humsynth/synth/model/joint_models.h>

#include <string>
#include <string_view>
#include <vector>

namespace humsynth::synth {

/// A segment and the segment it hangs from ("" for the root, the pelvis).
struct SegmentDef {
  std::string name;
  std::string parent;
};

/// The 15 segments in docs/file-formats.md order, parents before children.
const std::vector<SegmentDef>& Segments();

/// Index of `name` in Segments(), or -1.
int SegmentIndex(std::string_view name);

/// A joint of the default topology: name, type, parent and child segment (docs/file-formats.md).
struct JointDef {
  std::string name;
  JointType type;
  std::string parent;
  std::string child;
};

/// The paper's 13 joints plus the lumbar, parents before children. The lumbar is S: the paper
/// keeps it rigid (PaperTopology()), but a real trunk bends and twists, and a rigid one costs
/// 10–60 cm at the head on real captures (docs/file-formats.md).
const std::vector<JointDef>& DefaultJoints();

}  // namespace humsynth::synth
