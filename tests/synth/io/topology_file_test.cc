#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/io/topology_file.h>
#include <unistd.h>  // getpid

#include <filesystem>
#include <fstream>
#include <string>

#include "support/test_support.h"

namespace humsynth::synth {
namespace {

namespace fs = std::filesystem;
using humsynth::testing::ThrowsInputErrorWith;

// Degrees of freedom and moving joints of DefaultJoints() under `topology`.
struct Count {
  int dof = 0;
  int joints = 0;
};
Count CountOf(const Topology& topology) {
  Count c;
  for (const JointDef& def : DefaultJoints()) {
    const int dof = DegreesOfFreedom(topology.TypeOf(def));
    c.dof += dof;
    c.joints += dof > 0;
  }
  return c;
}

const JointDef& Lumbar() {
  for (const JointDef& def : DefaultJoints()) {
    if (def.name == "lumbar") return def;
  }
  throw std::logic_error("no lumbar in DefaultJoints()");
}

TEST(Topology, DefaultFreesTheLumbarAndThePapersKeepsItRigid) {
  // docs/file-formats.md: the paper's 13 joints and 27 degrees of freedom, plus the lumbar S.
  EXPECT_EQ(Topology{}.TypeOf(Lumbar()), JointType::kSpherical);
  EXPECT_EQ(CountOf(Topology{}).joints, 14);
  EXPECT_EQ(CountOf(Topology{}).dof, 30);
  const Topology paper = PaperTopology();
  EXPECT_EQ(paper.TypeOf(Lumbar()), JointType::kRigid);
  EXPECT_EQ(CountOf(paper).joints, 13);
  EXPECT_EQ(CountOf(paper).dof, 27);
  // Only the lumbar differs: every other joint keeps its default type.
  EXPECT_EQ(paper.types.size(), 1u);
}

TEST(TopologyFromOption, PaperAndDefaultAreBuiltInNames) {
  EXPECT_EQ(TopologyFromOption("paper").types, PaperTopology().types);
  EXPECT_TRUE(TopologyFromOption("default").types.empty());
}

TEST(TopologyFromOption, AnythingElseIsATopologyFile) {
  const fs::path dir =
      fs::temp_directory_path() / ("humsynth_topology_file_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A file named like a built-in is read when given as a path.
  const std::string path = (dir / "paper").string();
  std::ofstream(path) << R"({"format": "humsynth.topology/1", "joints": {"shoulder_l": "T"}})";
  const Topology t = TopologyFromOption(path);
  ASSERT_EQ(t.types.size(), 1u);
  EXPECT_EQ(t.types.at("shoulder_l"), JointType::kUniversal);

  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << R"({"format": "humsynth.topology/1", "joints": {"tail": "S"}})";
  EXPECT_TRUE(ThrowsInputErrorWith([&] { TopologyFromOption(bad); }, {bad, "tail"}));
  fs::remove_all(dir);
}

TEST(TopologyFromOption, UnknownNameOrMissingFileIsNamed) {
  EXPECT_TRUE(ThrowsInputErrorWith([] { TopologyFromOption("papr"); }, {"'papr'", "paper"}));
  EXPECT_TRUE(ThrowsInputErrorWith([] { TopologyFromOption("/nonexistent/topology.json"); },
                                   {"/nonexistent/topology.json", "cannot open"}));
}

}  // namespace
}  // namespace humsynth::synth
