#include <humsynth/synth/model/topology.h>

namespace humsynth::synth {

JointType Topology::TypeOf(const JointDef& joint) const {
  const auto it = types.find(joint.name);
  return it == types.end() ? joint.type : it->second;
}

Topology PaperTopology() { return Topology{{{"lumbar", JointType::kRigid}}}; }

}  // namespace humsynth::synth
