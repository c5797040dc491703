#pragma once

/// Which joint types a skeleton's joints take: the default topology (DefaultJoints()), the
/// paper's, or another one to try. Its file is io/topology_file.h.

#include <humsynth/synth/model/body_model.h>
#include <humsynth/synth/model/joint_models.h>

#include <map>
#include <string>

namespace humsynth::synth {

/// Joint types that differ from the default topology, DefaultJoints() (docs/file-formats.md:
/// never the names). Empty: the default.
struct Topology {
  std::map<std::string, JointType> types;
  JointType TypeOf(const JointDef& joint) const;
};

/// The paper's topology exactly: its 13 joints and 27 degrees of freedom, the lumbar rigid.
Topology PaperTopology();

}  // namespace humsynth::synth
