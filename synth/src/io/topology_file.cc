#include <humsynth/synth/base/atomic_file.h>
#include <humsynth/synth/base/input_error.h>
#include <humsynth/synth/io/topology_file.h>

#include <nlohmann/json.hpp>

#include "base/internal/text_format.h"

namespace humsynth::synth {

Topology ParseTopology(const std::string& text, const std::string& path) {
  const nlohmann::json doc = internal::ParseJson(text, path);
  if (!doc.is_object() || doc.value("format", std::string()) != "humsynth.topology/1") {
    throw InputError(path + ": \"format\" must be \"humsynth.topology/1\"");
  }
  if (!doc.contains("joints") || !doc["joints"].is_object()) {
    throw InputError(path + ": \"joints\" must be an object from joint name to R, T, S or rigid");
  }
  Topology topology;
  for (const auto& [name, type] : doc["joints"].items()) {
    bool known = false;
    for (const JointDef& joint : DefaultJoints()) known = known || joint.name == name;
    if (!known) throw InputError(path + ": joints: unknown joint '" + name + "'");
    if (!type.is_string())
      throw InputError(path + ": joints." + name + ": expected R, T, S or rigid");
    topology.types[name] = ParseJointType(type.get<std::string>(), path + ": joints." + name);
  }
  return topology;
}

Topology ReadTopology(const std::string& path) { return ParseTopology(ReadFileBytes(path), path); }

Topology TopologyFromOption(const std::string& name_or_path) {
  if (name_or_path == "paper") return PaperTopology();
  if (name_or_path == "default") return {};
  std::string text;
  try {
    text = ReadFileBytes(name_or_path);
  } catch (const InputError& e) {
    throw InputError("topology '" + name_or_path +
                     "' is neither a built-in one (paper, default) nor a readable "
                     "humsynth.topology/1 file (" +
                     e.what() + ")");
  }
  return ParseTopology(text, name_or_path);
}

}  // namespace humsynth::synth
