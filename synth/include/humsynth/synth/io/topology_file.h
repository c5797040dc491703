#pragma once

/// Topology files (`humsynth.topology/1`, docs/file-formats.md).

#include <humsynth/synth/model/topology.h>

#include <string>

namespace humsynth::synth {

/// `{"format": "humsynth.topology/1", "joints": {"lumbar": "S", "shoulder_l": "T"}}`. Throws
/// InputError naming the file and the joint for unknown joints or types.
Topology ParseTopology(const std::string& text, const std::string& path);
Topology ReadTopology(const std::string& path);

/// What `--topology` names: `paper` (PaperTopology()), `default` (DefaultJoints(), as if no
/// topology were given) or a topology file. The built-in names win over a file of the same name
/// (`./paper` reads the file). Throws InputError naming `name_or_path` when it is neither, and
/// ReadTopology's when the file is not a valid topology.
Topology TopologyFromOption(const std::string& name_or_path);

}  // namespace humsynth::synth
