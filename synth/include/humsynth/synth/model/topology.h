#pragma once

/// Which joint types a skeleton's joints take: the paper's topology, or another one to try. Its
/// file is io/topology_file.h.

#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/model/joint_models.h>

#include <map>
#include <string>

namespace humsynth::synth {

/// Joint types that differ from the paper's topology (docs/file-formats.md: never the names).
struct Topology {
  std::map<std::string, JointType> types;
  JointType TypeOf(const JointDef& joint) const;
};

}  // namespace humsynth::synth
