#include <humsynth/sim/chain_kinematics.h>

#include <stdexcept>

namespace humsynth::sim {

std::vector<synth::DualQuaterniond> MujocoLinkPoses(const mjModel& model, mjData& data,
                                                    const synth::Chain& chain,
                                                    const std::vector<std::string>& link_names,
                                                    const std::vector<double>& angles) {
  if (static_cast<int>(angles.size()) != chain.Dof()) {
    throw std::invalid_argument("chain '" + chain.name + "': expected " +
                                std::to_string(chain.Dof()) + " angles, got " +
                                std::to_string(angles.size()));
  }
  if (link_names.size() != chain.joints.size()) {
    throw std::invalid_argument("chain '" + chain.name + "': expected " +
                                std::to_string(chain.joints.size()) + " link names, got " +
                                std::to_string(link_names.size()));
  }
  mj_resetData(&model, &data);
  std::size_t next = 0;
  for (const synth::Joint& joint : chain.joints) {
    for (const std::string& hinge : joint.HingeNames()) {
      const int id = RequireId(model, mjOBJ_JOINT, hinge);
      data.qpos[model.jnt_qposadr[id]] = angles[next++];
    }
  }
  mj_kinematics(&model, &data);
  std::vector<synth::DualQuaterniond> poses;
  poses.reserve(link_names.size());
  for (const std::string& link : link_names) {
    poses.push_back(SitePose(model, data, RequireId(model, mjOBJ_SITE, link + "_frame")));
  }
  return poses;
}

}  // namespace humsynth::sim
