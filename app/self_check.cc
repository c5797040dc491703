#include "self_check.h"

#include <humsynth/mjcf_export/chain_mjcf.h>
#include <humsynth/sim/chain_kinematics.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/model/example_chains.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace humsynth::app {
namespace {

using synth::Chain;
using synth::DualQuaterniond;
using synth::Joint;

// Each result is a few dozen double operations on unit-size terms with lever arms under 2 m, so
// rounding stays near 100·eps·2 m ≈ 4e-14; 1e-12 leaves room without hiding a real mistake
// (a wrong sign or hinge order shows up at the 1e-2 level).
constexpr double kTolerance = 1e-12;

std::string Vec(const Eigen::Vector3d& v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "(%7.4f %7.4f %7.4f)", v.x(), v.y(), v.z());
  return buffer;
}

std::string Dq(const DualQuaterniond& q) {
  const auto v = q.vector8();
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "[%7.4f %7.4f %7.4f %7.4f | %7.4f %7.4f %7.4f %7.4f]", v[0],
                v[1], v[2], v[3], v[4], v[5], v[6], v[7]);
  return buffer;
}

struct CheckResult {
  double closed_form = 0.0;  // max ‖closed form − hinge product‖ over joints and poses
  double mujoco_m = 0.0;     // max position difference against MuJoCo, metres
  double mujoco_rad = 0.0;   // max rotation difference against MuJoCo, radians
};

CheckResult CheckChain(const Chain& chain, const std::vector<std::vector<double>>& poses,
                       std::ostream& out) {
  CheckResult result;
  out << "\n" << chain.name << ": ";
  for (std::size_t k = 0; k < chain.joints.size(); ++k) {
    out << (k ? "-" : "") << synth::JointTypeName(chain.joints[k].type);
  }
  out << " chain, " << chain.Dof() << " hinges (world frame, reference configuration)\n";
  for (const Joint& joint : chain.joints) {
    out << "  " << joint.name << "  " << synth::JointTypeName(joint.type)
        << "  c = " << Vec(joint.center) << "\n";
    for (std::size_t k = 0; k < joint.axes.size(); ++k) {
      out << "      g" << k + 1 << " = " << Vec(joint.axes[k]) << "\n";
    }
  }

  const std::string xml = mjcf_export::ChainToMjcf(chain);
  const std::vector<std::string> links = mjcf_export::ChainLinkNames(chain);
  sim::ModelPtr model = sim::LoadModelFromString(xml, chain.name + ".xml");
  sim::DataPtr data = sim::MakeData(*model);

  for (const std::vector<double>& angles : poses) {
    out << "  angles [deg]:";
    for (double a : angles) out << " " << std::lround(a * 180.0 / M_PI);
    out << "\n";
    const double* theta = angles.data();
    for (const Joint& joint : chain.joints) {
      const DualQuaterniond closed = joint.Displacement(theta);
      const DualQuaterniond product = synth::HingeProduct(joint.center, joint.axes, theta);
      const double diff = (closed.vector8() - product.vector8()).norm();
      result.closed_form = std::max(result.closed_form, diff);
      out << "    " << joint.name << " " << Dq(closed)
          << "  |closed form - hinge product| = " << diff << "\n";
      theta += joint.Dof();
    }
    const std::vector<DualQuaterniond> links_dq =
        synth::LinkDisplacements(chain, DualQuaterniond::Identity(), angles);
    const std::vector<DualQuaterniond> mujoco =
        sim::MujocoLinkPoses(*model, *data, chain, links, angles);
    for (std::size_t k = 0; k < links_dq.size(); ++k) {
      // MuJoCo gives the site's pose; the dual-quaternion chain gives its displacement from the
      // reference, where the site sits at the joint centre with world-aligned axes.
      const DualQuaterniond expected =
          links_dq[k] * DualQuaterniond::FromTranslation(chain.joints[k].center);
      result.mujoco_m = std::max(result.mujoco_m, synth::PositionError(expected, mujoco[k]));
      result.mujoco_rad = std::max(result.mujoco_rad, synth::RotationError(expected, mujoco[k]));
    }
    out << "    end link displacement " << Dq(links_dq.back()) << "\n";
  }
  return result;
}

}  // namespace

int RunSelfCheck(std::ostream& out) {
  out << "humsynth self-check: the paper's R, T and S joints as dual quaternions "
         "(Sect. IV-A), composed into chains (Eq. (6))\n"
      << "MuJoCo " << sim::MujocoVersionString() << "\n";
  const double d = M_PI / 180.0;
  const std::vector<std::vector<double>> arm_poses = {
      {30 * d, -20 * d, 45 * d, 90 * d, -60 * d, 25 * d},
      {-75 * d, 80 * d, -10 * d, 140 * d, 85 * d, -70 * d}};
  const std::vector<std::vector<double>> leg_poses = {
      {-40 * d, 10 * d, 15 * d, 70 * d, 5 * d, -20 * d},
      {95 * d, -30 * d, -45 * d, 120 * d, -15 * d, 35 * d}};

  CheckResult worst;
  for (const auto& [chain, poses] : {std::pair{synth::ExampleLeftArm(), arm_poses},
                                     std::pair{synth::ExampleLeftLeg(), leg_poses}}) {
    const CheckResult r = CheckChain(chain, poses, out);
    worst.closed_form = std::max(worst.closed_form, r.closed_form);
    worst.mujoco_m = std::max(worst.mujoco_m, r.mujoco_m);
    worst.mujoco_rad = std::max(worst.mujoco_rad, r.mujoco_rad);
  }
  const bool ok = worst.closed_form <= kTolerance && worst.mujoco_m <= kTolerance &&
                  worst.mujoco_rad <= kTolerance;
  out << "\nclosed forms vs hinge products: max difference " << worst.closed_form << "\n"
      << "Eq. (6) vs MuJoCo kinematics of the exported MJCF: max " << worst.mujoco_m << " m, "
      << worst.mujoco_rad << " rad\n"
      << "self-check " << (ok ? "passed" : "FAILED") << " (tolerance " << kTolerance << ")\n";
  return ok ? 0 : 1;
}

}  // namespace humsynth::app
