#pragma once

/// Forward kinematics of an exported chain in MuJoCo, to hold against the dual-quaternion chain.

#include <humsynth/sim/mujoco_model.h>
#include <humsynth/synth/model/joint_models.h>

#include <string>
#include <vector>

namespace humsynth::sim {

/// Sets every hinge of `chain` (looked up by Joint::HingeNames()) to `angles` (chain.Dof()
/// values, in the order of synth::LinkDisplacements), runs mj_kinematics and returns the world pose
/// of each site `<link>_frame`, one per joint. Sites were placed at the joint centres with
/// world-aligned frames, so pose k equals LinkDisplacements(...)[k] · (translation to centre k).
/// Throws std::invalid_argument for a wrong angle count, std::out_of_range for a missing name.
std::vector<synth::DualQuaterniond> MujocoLinkPoses(const mjModel& model, mjData& data,
                                                    const synth::Chain& chain,
                                                    const std::vector<std::string>& link_names,
                                                    const std::vector<double>& angles);

}  // namespace humsynth::sim
