#include <humsynth/mjcf_export/scene_mjcf.h>
#include <humsynth/synth/base/atomic_file.h>
#include <tinyxml2.h>

#include <filesystem>
#include <stdexcept>

#include "internal/embedded_scene.h"

namespace humsynth::mjcf_export {

std::string SceneMjcf(const std::string& avatar_file) {
  if (avatar_file.empty()) throw std::invalid_argument("SceneMjcf: empty avatar file name");
  tinyxml2::XMLDocument doc;
  // The scene is ours and compiled in: failing to parse it is a build defect, not bad input.
  if (doc.Parse(internal::EmbeddedAvatarScene()) != tinyxml2::XML_SUCCESS) {
    throw std::logic_error(std::string("scenes/avatar_scene.xml does not parse: ") +
                           doc.ErrorStr());
  }
  tinyxml2::XMLElement* include = doc.RootElement()->FirstChildElement("include");
  if (!include) throw std::logic_error("scenes/avatar_scene.xml has no <include>");
  include->SetAttribute("file", avatar_file.c_str());
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

std::string WriteScene(const std::string& dir, const std::string& avatar_file) {
  const std::string path = (std::filesystem::path(dir) / "scene.xml").string();
  synth::WriteFileAtomically(path, SceneMjcf(avatar_file));
  return path;
}

}  // namespace humsynth::mjcf_export
