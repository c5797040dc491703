#pragma once

// Reading the exporters' MJCF back with tinyxml2.

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <string>

namespace humsynth::mjcf_export {

/// The `<mujoco>` element of `xml`, parsed into `doc`, after checking the compiler settings every
/// humsynth MJCF file carries (angles in radians, autolimits: read alike by MuJoCo 2.2.2 and
/// 3.x). Null, with the failure recorded, when the text does not parse or has no such element.
inline const tinyxml2::XMLElement* ParseMujocoRoot(const std::string& xml,
                                                   tinyxml2::XMLDocument& doc) {
  EXPECT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.FirstChildElement("mujoco");
  EXPECT_NE(root, nullptr);
  if (root == nullptr) return nullptr;
  const tinyxml2::XMLElement* compiler = root->FirstChildElement("compiler");
  EXPECT_NE(compiler, nullptr);
  if (compiler != nullptr) {
    EXPECT_STREQ(compiler->Attribute("angle"), "radian");
    EXPECT_STREQ(compiler->Attribute("autolimits"), "true");
  }
  return root;
}

}  // namespace humsynth::mjcf_export
