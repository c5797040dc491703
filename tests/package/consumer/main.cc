// Uses each installed library once, with only the installed headers and the package's targets:
// synth (a dual quaternion, a joint, and a Ceres solve so static Ceres must link), mjcf_export
// (tinyxml2 behind it) and sim (MuJoCo). Prints one line per check; exits non-zero on the first
// that fails.

#include <humsynth/mjcf_export/chain_mjcf.h>
#include <humsynth/sim/chain_kinematics.h>
#include <humsynth/sim/mujoco_model.h>
#include <humsynth/synth/math/dual_quaternion.h>
#include <humsynth/synth/model/example_chains.h>
#include <humsynth/synth/synthesis/joint_estimate.h>
#include <humsynth/synth/model/joint_models.h>
#include <humsynth/synth/synthesis/joint_synthesis.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

namespace synth = humsynth::synth;

bool Check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what);
  return ok;
}

// Tolerances: exact math in double, a few hundred roundings at most, so 1e-9 is loose; the solve
// below fits noise-free data, so it recovers the axis to far better than 1e-6.
constexpr double kTol = 1e-9;

bool DualQuaternionComposes() {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const auto T_world_a = synth::DualQuaterniond::FromRotationTranslation(r, {0.1, -0.2, 0.3});
  return Check((T_world_a * T_world_a.inverse()).isApprox(synth::DualQuaterniond::Identity(), kTol),
               "a dual quaternion times its inverse is the identity");
}

bool RevoluteJointIsSolved() {
  const Eigen::Vector3d center(0.2, 0.1, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.1, 1.0, 0.05).normalized();
  synth::JointMotion motion;
  motion.parent_origin = center + Eigen::Vector3d(0, 0, 0.2);
  motion.child_origin = center - Eigen::Vector3d(0, 0, 0.2);
  for (int i = 0; i < 12; ++i) {
    motion.frames.push_back(i);
    motion.relative.push_back(synth::RevoluteDisplacement<double>(center, axis, 0.1 * i - 0.4));
  }
  const synth::JointEstimate estimate =
      synth::EstimateJoint("knee", synth::JointType::kRevolute, motion);
  const synth::JointSolution solution =
      synth::SolveJoint("knee", synth::JointType::kRevolute, motion, estimate);
  return Check(solution.report.converged && solution.joint.axes.size() == 1 &&
                   std::abs(solution.joint.axes[0].dot(axis)) > 1.0 - 1e-6,
               "Ceres recovers a revolute joint's axis");
}

bool MujocoFollowsTheChain() {
  const synth::Chain arm = synth::ExampleLeftArm();
  const std::string xml = humsynth::mjcf_export::ChainToMjcf(arm);
  humsynth::sim::ModelPtr model = humsynth::sim::LoadModelFromString(xml, "arm.xml");
  humsynth::sim::DataPtr data = humsynth::sim::MakeData(*model);
  const std::vector<std::string> links = humsynth::mjcf_export::ChainLinkNames(arm);
  std::vector<double> angles(arm.Dof());
  for (std::size_t k = 0; k < angles.size(); ++k) angles[k] = 0.1 * (k + 1);
  const std::vector<synth::DualQuaterniond> mujoco =
      humsynth::sim::MujocoLinkPoses(*model, *data, arm, links, angles);
  const std::vector<synth::DualQuaterniond> chain =
      synth::LinkDisplacements(arm, synth::DualQuaterniond::Identity(), angles);
  // Link k's site sits at joint k's centre with world-aligned axes at the reference pose.
  bool same = mujoco.size() == chain.size();
  for (std::size_t k = 0; same && k < chain.size(); ++k) {
    const auto at_center = synth::DualQuaterniond::FromTranslation(arm.joints[k].center);
    same = mujoco[k].isApproxDisplacement(chain[k] * at_center, kTol);
  }
  std::printf("MuJoCo %s\n", humsynth::sim::MujocoVersionString().c_str());
  return Check(same && humsynth::sim::TakeMujocoWarnings().empty(),
               "MuJoCo moves the exported arm like the dual-quaternion chain, with no warning");
}

}  // namespace

int main() {
  try {
    const bool ok = DualQuaternionComposes() && RevoluteJointIsSolved() && MujocoFollowsTheChain();
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "humsynth_consumer: %s\n", e.what());
    return 1;
  }
}
