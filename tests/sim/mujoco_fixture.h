#pragma once

#include <gtest/gtest.h>
#include <humsynth/sim/mujoco_model.h>

namespace humsynth::sim {

/// Fails any test during which MuJoCo raised a warning (docs/development.md): models must load and
/// run clean.
class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    InstallMujocoHandlers();
    TakeMujocoWarnings();
  }
  void TearDown() override {
    for (const std::string& warning : TakeMujocoWarnings())
      ADD_FAILURE() << "MuJoCo warning: " << warning;
  }
};

}  // namespace humsynth::sim
