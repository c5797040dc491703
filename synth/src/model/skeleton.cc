#include <humsynth/synth/model/skeleton.h>

namespace humsynth::synth {

const SkeletonJoint* Skeleton::find(const std::string& name) const {
  for (const SkeletonJoint& joint : joints) {
    if (joint.name == name) return &joint;
  }
  return nullptr;
}

std::vector<std::string> Skeleton::HingeNames() const {
  std::vector<std::string> names;
  for (const SkeletonJoint& joint : joints) {
    for (std::string& hinge : joint.joint().HingeNames()) names.push_back(std::move(hinge));
  }
  return names;
}

int Skeleton::Dof() const {
  int n = 0;
  for (const SkeletonJoint& joint : joints) n += DegreesOfFreedom(joint.type);
  return n;
}

}  // namespace humsynth::synth
