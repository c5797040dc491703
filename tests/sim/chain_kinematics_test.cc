// The dual-quaternion chain of Eq. (6) against MuJoCo's own kinematics of the exported MJCF: the
// two halves of humsynth agree on what a joint angle means.

#include <gtest/gtest.h>
#include <humsynth/mjcf_export/chain_mjcf.h>
#include <humsynth/sim/chain_kinematics.h>
#include <humsynth/synth/math/error_metric.h>
#include <humsynth/synth/model/example_chains.h>

#include "mujoco_fixture.h"
#include "support/test_support.h"

namespace humsynth::sim {
namespace {

using synth::DualQuaterniond;

using ChainKinematics = MujocoTest;

// MuJoCo composes body frames in double from the same axes and offsets (written with 17 digits,
// so bit-exact): both sides carry rounding of a few dozen operations on lever arms under 2 m.
constexpr double kTol = 1e-12;

TEST_F(ChainKinematics, ExportedChainLoadsWithMatchingStructure) {
  for (const synth::Chain& chain : {synth::ExampleLeftArm(), synth::ExampleLeftLeg()}) {
    ModelPtr model = LoadModelFromString(mjcf_export::ChainToMjcf(chain), chain.name + ".xml");
    EXPECT_EQ(model->nbody, static_cast<int>(chain.joints.size()) + 1);  // + world
    EXPECT_EQ(model->njnt, chain.Dof());
    EXPECT_EQ(model->nsite, static_cast<int>(chain.joints.size()) + 1);  // + chain_end
    Eigen::Vector3d parent = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < chain.joints.size(); ++k) {
      const synth::Joint& joint = chain.joints[k];
      const int body = RequireId(*model, mjOBJ_BODY, joint.name + "_link");
      const Eigen::Map<const Eigen::Vector3d> pos(model->body_pos + 3 * body);
      EXPECT_LE((pos - (joint.center - parent)).norm(), 1e-15) << joint.name;
      const auto hinges = joint.HingeNames();
      for (std::size_t h = 0; h < hinges.size(); ++h) {
        const int id = RequireId(*model, mjOBJ_JOINT, hinges[h]);
        EXPECT_EQ(model->jnt_bodyid[id], body);
        const Eigen::Map<const Eigen::Vector3d> axis(model->jnt_axis + 3 * id);
        // MuJoCo renormalises the axis: a rounding-level change.
        EXPECT_LE((axis - joint.axes[h]).norm(), 1e-15) << hinges[h];
      }
      parent = joint.center;
    }
  }
}

TEST_F(ChainKinematics, MujocoPosesEqualLinkDisplacements) {
  humsynth::testing::Sampler sampler;
  for (const synth::Chain& chain : {synth::ExampleLeftArm(), synth::ExampleLeftLeg()}) {
    ModelPtr model = LoadModelFromString(mjcf_export::ChainToMjcf(chain), chain.name + ".xml");
    DataPtr data = MakeData(*model);
    const auto links = mjcf_export::ChainLinkNames(chain);
    for (int i = 0; i < 100; ++i) {
      std::vector<double> angles(chain.Dof());
      for (double& a : angles) a = sampler.Uniform(-M_PI, M_PI);
      const auto expected = synth::LinkDisplacements(chain, DualQuaterniond::Identity(), angles);
      const auto actual = MujocoLinkPoses(*model, *data, chain, links, angles);
      ASSERT_EQ(actual.size(), expected.size());
      for (std::size_t k = 0; k < actual.size(); ++k) {
        // Sites sit at the joint centres with world-aligned axes at the reference.
        const DualQuaterniond site =
            expected[k] * DualQuaterniond::FromTranslation(chain.joints[k].center);
        EXPECT_LE(synth::PositionError(site, actual[k]), kTol) << chain.name << " link " << k;
        EXPECT_LE(synth::RotationError(site, actual[k]), kTol) << chain.name << " link " << k;
      }
    }
  }
}

TEST_F(ChainKinematics, WrongSizesThrow) {
  const synth::Chain arm = synth::ExampleLeftArm();
  ModelPtr model = LoadModelFromString(mjcf_export::ChainToMjcf(arm));
  DataPtr data = MakeData(*model);
  const auto links = mjcf_export::ChainLinkNames(arm);
  EXPECT_THROW(MujocoLinkPoses(*model, *data, arm, links, std::vector<double>(5)),
               std::invalid_argument);
  EXPECT_THROW(MujocoLinkPoses(*model, *data, arm, {"a"}, std::vector<double>(6)),
               std::invalid_argument);
}

}  // namespace
}  // namespace humsynth::sim
