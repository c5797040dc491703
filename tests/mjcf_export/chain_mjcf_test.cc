#include <gtest/gtest.h>
#include <humsynth/mjcf_export/chain_mjcf.h>
#include <humsynth/synth/model/example_chains.h>
#include <tinyxml2.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

#include "mjcf_export/mjcf_test_support.h"
#include "support/test_support.h"

namespace humsynth::mjcf_export {
namespace {

Eigen::Vector3d ParseVector(const char* text) {
  std::istringstream in(text);
  Eigen::Vector3d v;
  in >> v.x() >> v.y() >> v.z();
  return v;
}

TEST(FormatNumber, RoundTripsEveryDoubleExactly) {
  humsynth::testing::Sampler sampler;
  for (int i = 0; i < 1000; ++i) {
    const double value = sampler.Uniform(-1, 1) * std::pow(10.0, sampler.Uniform(-12, 6));
    EXPECT_EQ(std::strtod(FormatNumber(value).c_str(), nullptr), value);
  }
  EXPECT_EQ(std::strtod(FormatNumber(0.1).c_str(), nullptr), 0.1);
  EXPECT_EQ(FormatNumber(0.0), "0");
}

TEST(FormatNumber, RejectsNonFinite) {
  EXPECT_THROW(FormatNumber(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(FormatNumber(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(ChainToMjcf, WritesTheChainAsNestedBodiesWithItsHinges) {
  const synth::Chain arm = synth::ExampleLeftArm();
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* root = ParseMujocoRoot(ChainToMjcf(arm), doc);
  ASSERT_NE(root, nullptr);

  const tinyxml2::XMLElement* body =
      root->FirstChildElement("worldbody")->FirstChildElement("body");
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (const synth::Joint& joint : arm.joints) {
    ASSERT_NE(body, nullptr) << joint.name;
    EXPECT_EQ(std::string(body->Attribute("name")), joint.name + "_link");
    // 17 significant digits: positions and axes come back bit-identical.
    origin += ParseVector(body->Attribute("pos"));
    EXPECT_LE((origin - joint.center).norm(), 4 * std::numeric_limits<double>::epsilon());
    const tinyxml2::XMLElement* hinge = body->FirstChildElement("joint");
    for (std::size_t k = 0; k < joint.axes.size(); ++k) {
      ASSERT_NE(hinge, nullptr);
      EXPECT_EQ(std::string(hinge->Attribute("name")), joint.HingeNames()[k]);
      EXPECT_STREQ(hinge->Attribute("type"), "hinge");
      EXPECT_EQ(ParseVector(hinge->Attribute("axis")), joint.axes[k]);
      hinge = hinge->NextSiblingElement("joint");
    }
    EXPECT_EQ(hinge, nullptr) << "extra hinge in " << joint.name;
    body = body->FirstChildElement("body") ? body->FirstChildElement("body") : nullptr;
  }
}

TEST(ChainToMjcf, UsesGivenLinkNames) {
  ChainMjcfOptions options;
  options.link_names = {"upper_arm_l", "forearm_l", "hand_l"};
  const std::string xml = ChainToMjcf(synth::ExampleLeftArm(), options);
  for (const auto& name : options.link_names) {
    EXPECT_NE(xml.find("name=\"" + name + "\""), std::string::npos) << name;
    EXPECT_NE(xml.find("name=\"" + name + "_frame\""), std::string::npos) << name;
  }
}

TEST(ChainToMjcf, RejectsEmptyChainsAndWrongNameCounts) {
  EXPECT_THROW(ChainToMjcf(synth::Chain{"empty", {}}), std::invalid_argument);
  ChainMjcfOptions options;
  options.link_names = {"only_one"};
  EXPECT_THROW(ChainToMjcf(synth::ExampleLeftArm(), options), std::invalid_argument);
}

TEST(ChainToMjcf, RefusesNonFiniteGeometry) {
  synth::Chain arm = synth::ExampleLeftArm();
  arm.joints[1].center.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ChainToMjcf(arm), std::invalid_argument);
}

}  // namespace
}  // namespace humsynth::mjcf_export
