#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/sim/mujoco_model.h>
#include <humsynth/synth/base/input_error.h>

#include <filesystem>
#include <fstream>

#include "mujoco_fixture.h"
#include "support/test_support.h"

namespace humsynth::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using MujocoModel = MujocoTest;

constexpr const char* kPendulum = R"(<mujoco model="pendulum">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <body name="link" pos="0 0 1">
      <joint name="swing" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.05"/>
      <site name="tip" pos="0 0 -0.5"/>
    </body>
  </worldbody>
</mujoco>
)";

TEST_F(MujocoModel, LoadsFromAString) {
  ModelPtr model = LoadModelFromString(kPendulum, "pendulum.xml");
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(model->njnt, 1);
  EXPECT_EQ(model->nsite, 1);
  DataPtr data = MakeData(*model);
  data->qpos[0] = M_PI / 2;  // swing the tip to -x about +y
  mj_kinematics(model.get(), data.get());
  const auto tip = SitePose(*model, *data, RequireId(*model, mjOBJ_SITE, "tip"));
  EXPECT_NEAR((tip.translation() - Eigen::Vector3d(-0.5, 0, 1)).norm(), 0.0, 1e-15);
}

TEST_F(MujocoModel, LoadsFromAFile) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "humsynth_pendulum.xml";
  std::ofstream(path) << kPendulum;
  ModelPtr model = LoadModelFromFile(path.string());
  EXPECT_EQ(model->nbody, 2);
  std::filesystem::remove(path);
}

TEST_F(MujocoModel, CompilesAModelWithItsIncludeFromMemoryNotFromDisk) {
  // Beside the main file's name lies another avatar.xml on disk; MuJoCo would resolve the include
  // there were it not in the virtual file system. The text in memory must be the one compiled.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "humsynth_mujoco_model_test_vfs";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "avatar.xml")
      << "<mujoco><worldbody><body name=\"on_disk\"><geom size=\"0.1\"/></body></worldbody>"
         "</mujoco>";
  const std::string scene =
      "<mujoco><include file=\"avatar.xml\"/><worldbody>"
      "<geom name=\"floor\" type=\"plane\" size=\"1 1 0.1\"/></worldbody></mujoco>";
  const std::string main = (dir / "scene.xml").string();
  ModelPtr model =
      LoadModelFromMemory({{main, scene}, {(dir / "avatar.xml").string(), kPendulum}}, main);
  std::filesystem::remove_all(dir);
  ASSERT_NE(model, nullptr);
  EXPECT_GE(mj_name2id(model.get(), mjOBJ_JOINT, "swing"), 0);
  EXPECT_GE(mj_name2id(model.get(), mjOBJ_GEOM, "floor"), 0);
  EXPECT_LT(mj_name2id(model.get(), mjOBJ_BODY, "on_disk"), 0);
}

TEST_F(MujocoModel, FilesInMemoryNeedDistinctBaseNamesAndTheMainOneAmongThem) {
  // MuJoCo's virtual file system keys a file by its base name in lower case.
  EXPECT_TRUE(humsynth::testing::ThrowsInputErrorWith(
      [] {
        LoadModelFromMemory({{"/a/avatar.xml", kPendulum}, {"/b/Avatar.xml", kPendulum}},
                            "/a/avatar.xml");
      },
      {"/b/Avatar.xml", "another model file"}));
  EXPECT_THROW(LoadModelFromMemory({{"a.xml", kPendulum}}, "b.xml"), std::invalid_argument);
  try {
    LoadModelFromMemory({{"scene.xml", "<mujoco><include file=\"avatar.xml\"/></mujoco>"},
                         {"avatar.xml", "<mujoco><worldbody><body pos=\"0 0\">"}},
                        "scene.xml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.xml: MuJoCo could not load the model"));
  }
}

TEST_F(MujocoModel, BadXmlIsInputErrorWithMujocosMessage) {
  try {
    LoadModelFromString("<mujoco>\n  <worldbody>\n    <body pos=\"0 0\">\n", "broken.xml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken.xml"));
    EXPECT_THAT(e.what(), HasSubstr("Line number=3"));  // tinyxml2's words, passed on
    EXPECT_THAT(e.what(), Not(HasSubstr("\n")));
  }
  try {
    LoadModelFromString(
        "<mujoco><worldbody><body><joint type=\"hinge\" range=\"0 1\"/>"
        "<geom size=\"0.1\"/></body></worldbody></mujoco>",
        "limits.xml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    // 2.2.2 rejects a range without limited="true" unless autolimits is on.
    EXPECT_THAT(e.what(), HasSubstr("limits.xml"));
  }
}

TEST_F(MujocoModel, MissingFileIsInputError) {
  EXPECT_THROW(LoadModelFromFile("/nonexistent/avatar.xml"), InputError);
}

TEST_F(MujocoModel, MujocoErrorsBecomeExceptionsAndWriteNoLog) {
  // MuJoCo's default would print "Press Enter to exit", wait on stdin and write MUJOCO_LOG.TXT.
  std::filesystem::remove("MUJOCO_LOG.TXT");
  EXPECT_THROW(mju_error("simulated failure"), MujocoError);
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

TEST(MujocoWarnings, AreCollectedNotPrinted) {
  InstallMujocoHandlers();
  TakeMujocoWarnings();
  mju_warning("first");
  mju_warning("second");
  const auto warnings = TakeMujocoWarnings();
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_THAT(warnings[0], HasSubstr("first"));
  EXPECT_TRUE(TakeMujocoWarnings().empty());
}

TEST_F(MujocoModel, RequireIdNamesTheMissingObject) {
  ModelPtr model = LoadModelFromString(kPendulum);
  EXPECT_EQ(RequireId(*model, mjOBJ_JOINT, "swing"), 0);
  try {
    RequireId(*model, mjOBJ_SITE, "hand_l_end");
    FAIL() << "expected out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("hand_l_end"));
  }
  DataPtr data = MakeData(*model);
  EXPECT_THROW(SitePose(*model, *data, 5), std::out_of_range);
}

TEST(MujocoVersion, LibraryMatchesHeader) {
  // A mismatch means the program was built against one MuJoCo and runs with another.
  const int header = mjVERSION_HEADER;
  EXPECT_EQ(mj_version(), header);
  EXPECT_EQ(MujocoVersionString(), std::to_string(header / 100) + "." +
                                       std::to_string(header / 10 % 10) + "." +
                                       std::to_string(header % 10));
}

}  // namespace
}  // namespace humsynth::sim
