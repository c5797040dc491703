#pragma once

/// Topology files (`humsynth.topology/1`, docs/file-formats.md).

#include <humsynth/synth/model/topology.h>

#include <string>

namespace humsynth::synth {

/// `{"format": "humsynth.topology/1", "joints": {"lumbar": "S", "shoulder_l": "T"}}`. Throws
/// InputError naming the file and the joint for unknown joints or types.
Topology ParseTopology(const std::string& text, const std::string& path);
Topology ReadTopology(const std::string& path);

}  // namespace humsynth::synth
